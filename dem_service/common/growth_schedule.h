#pragma once
// packing.method = grow-relax, both engines: the grains grow from packing.initial_scale to full
// size in packing.growth_stages equal steps, relaxed at each (spec section 3). Intermediate
// stages need only be roughly balanced (10x the tolerance); the last one to the tolerance. The
// step budget is shared out as it goes: what a stage leaves unused passes to the next.
#include <algorithm>
#include <cstdint>

#include "dem_service/common/numerical_error.h"

namespace mushy::dem {

// packing.growth_stages' range, as the schema declares it (support/schema/dem_keys.cc).
inline constexpr std::uint32_t kMaxGrowthStages = 1000;

// relax(scale, tolerance, max_steps, residual) -> steps taken. Returns the steps of all stages.
template <class Relax>
std::uint64_t relax_growing(double scale0, std::uint32_t stages, double tolerance,
                            std::uint64_t budget, const ProgressFn& progress, Relax&& relax,
                            double& residual) {
  std::uint64_t steps = 0;
  // 64-bit counters: stages + 1 must not wrap to 0 (a division by zero) whatever `stages` is.
  const std::uint64_t n = stages;
  for (std::uint64_t k = 0; k <= n; ++k) {
    const double s = n == 0 ? 1.0 : scale0 + (1.0 - scale0) * static_cast<double>(k) / n;
    const double tol = k == n ? tolerance : 10.0 * tolerance;
    const std::uint64_t left = budget - std::min(budget, steps);
    const std::uint64_t share = k == n ? left : left / (n + 1 - k);
    steps += relax(s, tol, share, residual);
    if (progress) progress("packing", static_cast<double>(k + 1) / static_cast<double>(n + 1));
  }
  return steps;
}

}  // namespace mushy::dem
