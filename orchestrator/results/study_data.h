// What `mushy study` measured, as the study's report, plots and study.h5 read it: per knob
// level the mean of each observable over the seeds, its seed spread and its error against the
// knob's reference, and what the level cost. Plain data; orchestrator/batch/ computes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace mushy::results {

// One observable at one level, over its completed seeds.
struct ObservableStats {
  std::string name;                 // "alignment", "crop_loss", "mean_interface_pressure", ...
  std::string unit;                 // "", "Pa", "N", "m^3"
  std::vector<double> curve_mean;   // at StudyData::reductions; NaN where a run did not reach
  std::vector<double> end_mean;     // at the end: 1 value, or nx*ny cells for a grid
  // Sample standard deviation over the seeds (NaN with fewer than 2): the largest over the
  // curve's points, and the largest over the end values.
  double curve_spread = 0, end_spread = 0;
  // Largest |mean - reference| over the curve's points and over the end values (NaN when the
  // level or the reference has no finite value there).
  double curve_error = 0, end_error = 0;
};

// One setting of the study: a knob at a level (the case's own value for the base setting).
struct StudyLevel {
  std::string knob;   // "time.mass_scaling"; "" for the base case as it is
  std::string level;  // the value as given on --vary, "1e7"
  double value = 0;   // the level as a number (NaN for a non-numeric level)
  bool reference = false;  // this level is the knob's reference (most accurate level)
  std::size_t runs = 0, completed = 0;
  double cpu_time = 0, wall_time = 0, dem_steps = 0;  // means over the completed seeds (s, s, -)
  std::vector<ObservableStats> observables;
};

// How one knob's reference was made.
struct StudyKnob {
  std::string key;
  // "level 1e5 (most accurate)" or "Richardson extrapolation from 1e5, 1e6, 1e7".
  std::string reference;
  double observed_order = 0;  // Richardson's observed order of the final A; NaN otherwise
  std::vector<std::size_t> levels;  // indices into StudyData::levels, least to most accurate
  std::vector<ObservableStats> reference_values;  // curve_mean / end_mean of the reference
};

// One run of the study: a level at one seed, as the pool ran it.
struct StudyRun {
  std::string knob, level;  // as its StudyLevel
  std::size_t level_index = 0;
  uint64_t seed = 0;
  std::string folder;  // the run's folder, relative to the study's
  std::string status;  // "completed", or "failed: <why>"
  double cpu_time = 0, wall_time = 0, dem_steps = 0;  // s (this process and its services), s, -
  bool resumed = false;  // continued from a checkpoint: cpu_time counts the last process only
  // This run's values (curve_mean / end_mean hold the run's own) and errors against the
  // knob's reference; spreads unused (0).
  std::vector<ObservableStats> observables;
};

struct StudyData {
  std::string case_name;
  std::string case_file;
  std::vector<std::string> sets;  // the --set overrides every run took
  std::vector<double> reductions;  // the curve points: every 5 % of reduction, from 0
  std::vector<StudyLevel> levels;
  std::vector<StudyKnob> knobs;
  std::vector<StudyRun> runs;
};

}  // namespace mushy::results
