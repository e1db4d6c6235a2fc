#pragma once
// packing.method = grow-relax, both engines: the grains grow from packing.initial_scale to full
// size in packing.growth_stages equal steps, relaxed at each (spec section 3). Intermediate
// stages need only be roughly balanced (10x the tolerance); the last one to the tolerance. The
// step budget is shared out as it goes: what a stage leaves unused passes to the next.
#include <algorithm>
#include <cstdint>

#include "dem_service/common/numerical_error.h"

namespace mushy::dem {

// relax(scale, tolerance, max_steps, residual) -> steps taken. Returns the steps of all stages.
template <class Relax>
std::uint64_t relax_growing(double scale0, std::uint32_t stages, double tolerance,
                            std::uint64_t budget, const ProgressFn& progress, Relax&& relax,
                            double& residual) {
  std::uint64_t steps = 0;
  for (std::uint32_t k = 0; k <= stages; ++k) {
    const double s = scale0 + (1.0 - scale0) * k / stages;
    const double tol = k == stages ? tolerance : 10.0 * tolerance;
    const std::uint64_t left = budget - std::min(budget, steps);
    const std::uint64_t share = k == stages ? left : left / (stages + 1 - k);
    steps += relax(s, tol, share, residual);
    if (progress) progress("packing", static_cast<double>(k + 1) / (stages + 1));
  }
  return steps;
}

}  // namespace mushy::dem
