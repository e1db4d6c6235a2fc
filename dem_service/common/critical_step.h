#pragma once
// The critical time step of the explicit integration, both engines: symplectic Euler is stable
// for ω Δt < 2 on an undamped oscillator; with a dashpot of ratio ζ the bound is
// (2/ω)(√(1+ζ²) − ζ). Each engine bounds ω by its own shapes (engine2d/time_step.h,
// engine3d/time_step3d.h).
#include <cmath>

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

}  // namespace mushy::dem
