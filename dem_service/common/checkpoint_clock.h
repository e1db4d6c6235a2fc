#pragma once
// The clock a checkpoint restores, both engines: the time, the step, the critical step and the
// minor semi-axis the step was chosen for (the 3D engine adds its dissipated energy). A file
// that breaks 0 < time_step <= critical_time_step would integrate past the stability bound.
#include <cmath>
#include <optional>
#include <string>

#include "dem_service/common/param_text.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem {

struct CheckpointClock {
  double time = 0.0, dt = 0.0, dt_critical = 0.0, r_min = 0.0;
  std::optional<double> dissipated;  // J (3D)
};

// Fails the read (StateReader::fail) naming the values unless the clock can continue.
inline void check_clock(StateReader& r, const CheckpointClock& c) {
  const bool energy_ok = !c.dissipated || std::isfinite(*c.dissipated);
  if (c.dt > 0.0 && c.dt_critical >= c.dt && c.r_min > 0.0 && std::isfinite(c.time) && energy_ok)
    return;
  std::string m = "time_step = " + param_text(c.dt) +
                  ", critical_time_step = " + param_text(c.dt_critical) +
                  ", minor_semi_axis = " + param_text(c.r_min) + ", time = " + param_text(c.time);
  if (c.dissipated) m += ", dissipated = " + param_text(*c.dissipated);
  r.fail(m + ": needs 0 < time_step <= critical_time_step, a positive semi-axis, a finite time" +
         (c.dissipated ? " and energy" : ""));
}

}  // namespace mushy::dem
