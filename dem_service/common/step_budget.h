#pragma once
// The DEM steps of one increment, bounded: a span that needs more steps than any run could
// take (a target time of 1e300 s, a die speed of 1e-300 mm/s) is refused naming the field,
// rather than cast to an integer out of range (0 steps, issue 17).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "dem_service/common/param_text.h"

namespace mushy::dem {

// More steps than any increment of a forming run takes (a day of stepping at 1e-5 s a step).
inline constexpr double kMaxStepsPerIncrement = 1e10;

// ceil(span / dt), at least 1; throws std::invalid_argument beyond kMaxStepsPerIncrement.
inline std::uint64_t increment_steps(double span, double dt) {
  const double steps = std::ceil(span / dt * (1.0 - 1e-12));
  if (!(steps <= kMaxStepsPerIncrement))
    throw std::invalid_argument(
        "dem_advance.target.time: the increment of " + message_text(span) +
        " s (DEM clock) needs " + message_text(steps) + " steps of " + message_text(dt) +
        " s, more than the budget of " + message_text(kMaxStepsPerIncrement) +
        " steps per increment; make the increments shorter (stroke.die_speed, "
        "stroke.increments) or the time step longer (time.mass_scaling)");
  return std::max<std::uint64_t>(static_cast<std::uint64_t>(steps), 1);
}

}  // namespace mushy::dem
