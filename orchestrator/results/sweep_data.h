// What `mushy sweep` measured, for sweep.h5 and sweep.txt: every working condition with its
// seeds' means and spreads of C [3.1], cropped A [3.3], A and peak die load, every run, the
// chosen condition and the Pareto front. Plain data; orchestrator/batch/ computes it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace mushy::results {

struct SweepConditionRecord {
  std::vector<std::string> levels;  // per factor (SweepData::factors); "" = the case's own
  std::size_t stage = 0;            // one-factor: the factor varied (0-based); grid: 0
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

struct SweepData {
  std::string sweep_file, case_file, strategy;
  std::vector<std::string> sets;
  std::vector<std::string> factors;
  std::optional<double> min_cropped_alignment;
  std::vector<SweepConditionRecord> conditions;
  std::vector<SweepRunRecord> runs;
  std::optional<std::size_t> best;
  bool best_meets_bound = true;
};

void write_sweep_h5(const SweepData& d, const std::string& path);
void write_sweep_text(const SweepData& d, const std::string& path);

}  // namespace mushy::results
