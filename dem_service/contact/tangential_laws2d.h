#pragma once
// Tangential contact sub-models with history (the accumulated tangential displacement γ).
#include <cmath>
#include <string_view>

namespace mushy::dem {

struct TangentialResult {
  double force = 0.0;        // along the tangent, on body 2
  double dissipation = 0.0;  // power lost to the dashpot and to sliding (W)
};

// [2.4]: F_t = ½ K_t γ while it stays below μ F_n, else μ F_n (sliding); γ is the accumulated
// relative tangential displacement, reset to the slip limit when sliding so the spring never
// stores more than μ F_n. A dashpot (fraction of critical) damps sticking contacts.
struct CoulombSpring {
  double stiffness = 0.0;      // N/m: ½ K_t for the thesis-half-spring law (law_registry.h)
  double damping_ratio = 0.0;  // of critical

  // slip_speed: tangential velocity of body 2 relative to body 1 at the contact point.
  TangentialResult force(double& gamma, double slip_speed, double dt, double normal_force,
                         double friction, double reduced_mass) const {
    gamma += slip_speed * dt;
    const double c = 2.0 * damping_ratio * std::sqrt(reduced_mass * stiffness);
    double f = -(stiffness * gamma + c * slip_speed);
    const double limit = friction * normal_force;
    TangentialResult r;
    if (std::abs(f) > limit) {
      f = std::copysign(limit, f);
      gamma = stiffness > 0.0 ? -f / stiffness : 0.0;
      r.dissipation = -f * slip_speed;  // sliding work, always ≥ 0 (f opposes slip)
    } else {
      r.dissipation = c * slip_speed * slip_speed;
    }
    if (r.dissipation < 0.0) r.dissipation = 0.0;
    r.force = f;
    return r;
  }
  double energy(double gamma) const { return 0.5 * stiffness * gamma * gamma; }
};

// No tangential force (packing relaxation, frictionless runs).
struct Frictionless {
  double stiffness = 0.0;
  TangentialResult force(double&, double, double, double, double, double) const { return {}; }
  double energy(double) const { return 0.0; }
};

}  // namespace mushy::dem
