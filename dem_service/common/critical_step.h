#pragma once
// The critical time step of the explicit integration, both engines: symplectic Euler is stable
// for ω Δt < 2 on an undamped oscillator; with a dashpot of ratio ζ the bound is
// (2/ω)(√(1+ζ²) − ζ). Each engine bounds ω by its own shapes (engine2d/time_step.h,
// engine3d/time_step3d.h).
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace mushy::dem {

struct CriticalStep {
  double dt = 0.0;     // s
  double omega = 0.0;  // rad/s, the highest contact frequency considered
};

// ω² = 2 k w: one spring of stiffness k between two equal worst-case grains, w = max over the
// grains of 1/m + R²/I (R the lever arm, I the moment of inertia it turns against).
inline CriticalStep critical_step(double k, double worst, double zeta) {
  CriticalStep s;
  s.omega = std::sqrt(2.0 * k * worst);
  s.dt = s.omega > 0.0 ? 2.0 / s.omega * (std::sqrt(1.0 + zeta * zeta) - zeta) : 0.0;
  return s;
}

// The step a run takes: time.time_step when set (refused above the critical step, with what to
// change), else time.safety x critical. spring: the stiffest contact spring (N/m), lightest: the
// lightest grain after mass scaling (kg), both for the message only.
inline double chosen_time_step(const std::optional<double>& time_step, double safety,
                               double dt_critical, double spring, double lightest) {
  if (!time_step) return safety * dt_critical;
  if (*time_step > dt_critical) {
    std::ostringstream m;
    m << "time.time_step = " << *time_step << " s exceeds the critical time step " << dt_critical
      << " s of this case (spring " << spring << " N/m, lightest grain " << lightest
      << " kg after mass scaling): use a step below it, raise time.mass_scaling, or unset "
         "time.time_step to take time.safety x critical";
    throw std::invalid_argument(m.str());
  }
  return *time_step;
}

}  // namespace mushy::dem
