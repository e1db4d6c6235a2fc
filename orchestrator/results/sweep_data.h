// What `mushy sweep` measured, for sweep.h5 and sweep.txt: every working condition with its
// seeds' means and spreads of C [3.1], cropped A [3.3], A and peak die load, every run, the
// chosen condition and the Pareto front. Plain data; orchestrator/batch/ computes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mushy::results {

struct SweepConditionRecord {
  std::vector<std::string> levels;  // per factor (SweepData::factors); "" = the case's own
  // one-factor: the factor varied (0-based); grid: 0; optimise: 0 the design, then the round
  std::size_t stage = 0;
  std::size_t runs = 0, completed = 0;
  double crop_loss = 0, crop_loss_spread = 0;
  double cropped_alignment = 0, cropped_alignment_spread = 0;
  double alignment = 0, alignment_spread = 0;
  double peak_die_load = 0, peak_die_load_spread = 0;  // N
  bool pareto = false;
};

struct SweepRunRecord {
  std::size_t condition = 0;
  uint64_t seed = 0;
  std::string folder, status;
  double cpu_time = 0, wall_time = 0;
  double crop_loss = 0, cropped_alignment = 0, alignment = 0, peak_die_load = 0;
};

// optimise: the final fits along one factor, the others at the optimum.
struct SweepProfile {
  std::vector<double> value;  // in the factor's unit
  std::vector<double> crop_loss, crop_loss_se, cropped_alignment, cropped_alignment_se;
};

// optimise: the optimum of the final response surfaces (orchestrator/batch/surface_optimiser.h).
struct SweepOptimum {
  std::vector<double> values, spreads;  // per factor, in its unit; spread: over coefficient draws
  std::vector<std::string> units;
  double crop_loss = 0, crop_loss_se = 0;  // the surfaces' prediction and its standard error
  double cropped_alignment = 0, cropped_alignment_se = 0;
  bool meets_bound = true;
  // The fits: residual and pure-error (seed) standard deviations, points and observations.
  double crop_loss_residual_std = 0, crop_loss_pure_error_std = 0;
  double cropped_alignment_residual_std = 0, cropped_alignment_pure_error_std = 0;
  std::size_t points = 0, observations = 0;
  std::optional<std::size_t> confirmation;  // the condition run at the optimum predicted before
  std::vector<SweepProfile> profiles;       // per factor
  std::vector<std::pair<double, double>> ranges;  // per factor, the range searched
};

struct SweepData {
  std::string sweep_file, case_file, strategy;
  std::vector<std::string> sets;
  std::vector<std::string> factors;
  std::optional<double> min_cropped_alignment;
  std::vector<SweepConditionRecord> conditions;
  std::vector<SweepRunRecord> runs;
  std::optional<std::size_t> best;
  bool best_meets_bound = true;
  std::optional<SweepOptimum> optimum;
};

void write_sweep_h5(const SweepData& d, const std::string& path);
void write_sweep_text(const SweepData& d, const std::string& path);

}  // namespace mushy::results
