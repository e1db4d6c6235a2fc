// A sweep file (`mushy sweep SWEEP.toml`): the base case, the working conditions to vary (any
// case keys, each with its levels), the seeds, the strategy and the objective of thesis ch. 3:
// the least crop loss C [3.1] whose cropped alignment A [3.3] reaches a bound.
//
//   case = "../plane_strain_capsule.toml"   # relative to the sweep file
//   seeds = 5
//   strategy = "one-factor"                 # or "grid", or "optimise"
//   [objective]
//   min_cropped_alignment = 0.9             # optional
//   [set]                                   # overrides for every run
//   "stroke.final_reduction" = "35 %"
//   [[factors]]
//   key = "fem.capsule_volume_rate"
//   levels = ["20 %", "30 %", "40 %", "50 %", "60 %"]
//   # or range = [20, 60] with unit = "%": `count` equal steps (one-factor, grid), or the
//   # continuous interval the optimiser searches (optimise, with [optimise] budget = N);
//   # scale = "log" for equal ratios (positive ranges)
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mushy::batch {

struct SweepFactor {
  std::string key;
  std::vector<std::string> levels;  // as --set values; empty for optimise's ranges
  // range = [lo, hi] in `unit`: optimise searches it; one-factor and grid take `count` levels.
  std::optional<std::pair<double, double>> range;
  std::string unit;
  bool log_scale = false;  // scale = "log": equal ratios (an aspect ratio), not equal steps
  // A value in the range as a --set value ("35 %").
  std::string level_at(double value) const;
  // The value at a coded position in [-1, 1] across the range (linear or logarithmic), and the
  // half-width in the factor's unit of coded +- spread there.
  double value_at(double coded) const;
  double spread_at(double coded, double spread) const;
  // The levels to validate against the case before anything runs (a range's ends).
  std::vector<std::string> checked_levels() const;
};

struct SweepSpec {
  std::filesystem::path file;
  std::filesystem::path case_file;  // resolved against the sweep file's folder
  std::vector<std::string> sets;    // [set], then --set
  std::size_t seeds = 3;
  std::string strategy = "one-factor";
  std::optional<double> min_cropped_alignment;
  std::size_t budget = 0;  // optimise: conditions in all (0: the design's and 5 more)
  std::vector<SweepFactor> factors;
};

// Throws std::invalid_argument naming the file, the entry and what is allowed. Each level is
// validated against the case (a bad one names the key and the level) before anything runs.
SweepSpec read_sweep_spec(const std::filesystem::path& file);

}  // namespace mushy::batch
