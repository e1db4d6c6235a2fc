// The numbers of a sweep: each working condition's crop loss C [3.1], cropped alignment A
// [3.3], alignment and peak die load over its seeds, the condition the objective chooses, and
// the Pareto front of (least C, largest cropped A).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "orchestrator/batch/sweep_spec.h"

namespace mushy::batch {

// Factor levels set by a condition (the others are the case's own).
using Settings = std::vector<std::pair<std::string, std::string>>;

// "key=level, key=level", or "the case as it is".
std::string describe(const Settings& s);

struct SeedValues {
  double crop_loss, cropped_alignment, alignment, peak_die_load;
};

struct ConditionStats {
  std::size_t runs = 0, completed = 0;
  // Means over the completed seeds and sample standard deviations (NaN with fewer than 2).
  double crop_loss = 0, crop_loss_spread = 0;
  double cropped_alignment = 0, cropped_alignment_spread = 0;
  double alignment = 0, alignment_spread = 0;
  double peak_die_load = 0, peak_die_load_spread = 0;
};

ConditionStats condition_stats(const std::vector<SeedValues>& completed, std::size_t runs);

// The objective among `candidates`: the least mean C whose mean cropped A reaches the bound
// (every candidate without one); equal C: the larger cropped A, then the earlier. None reaches it:
// the largest mean cropped A, with meets_bound false. No candidate completed: index empty.
struct Choice {
  std::optional<std::size_t> index;
  bool meets_bound = true;
};
Choice choose_best(const std::vector<ConditionStats>& stats,
                   const std::vector<std::size_t>& candidates, std::optional<double> bound);

// The conditions no other beats in both (C no larger, cropped A no smaller, one strictly), in
// order of C.
std::vector<std::size_t> pareto_front(const std::vector<ConditionStats>& stats);

// Every combination of the factors' levels (the first factor slowest).
std::vector<Settings> grid_conditions(const std::vector<SweepFactor>& factors);

}  // namespace mushy::batch
