#pragma once
// Normal contact sub-models. Each is a small value type with the same few members, so the
// combined model (contact_model.h) is chosen once and inlined in the hot loop.
#include <algorithm>
#include <cmath>
#include <string_view>

namespace mushy::dem {

// A linear spring and a dashpot whose coefficient is a fraction of critical for the pair's
// reduced mass (the thesis leaves the damping unstated; spec section 9). The force never pulls:
// a dashpot cannot glue grains. The registry (law_registry.h) sets the stiffness by the law's
// name: ½ K_n for "thesis-half-spring" ([2.2], two elements share one overlap), K_n for
// "linear-spring" ([4.18]).
struct SpringDashpot {
  double stiffness = 0.0;      // N/m
  double damping_ratio = 0.0;  // of critical

  // closing_speed > 0 while the bodies approach.
  double force(double overlap, double closing_speed, double reduced_mass) const {
    const double c = damping_coefficient(reduced_mass);
    return std::max(0.0, stiffness * overlap + c * closing_speed);
  }
  double damping_coefficient(double reduced_mass) const {
    return 2.0 * damping_ratio * std::sqrt(reduced_mass * stiffness);
  }
  double energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }
};

// Elastic normal spring only: what the packing relaxation minimises.
struct ElasticNormal {
  double stiffness = 0.0;
  double force(double overlap, double, double) const { return stiffness * overlap; }
  double damping_coefficient(double) const { return 0.0; }
  double energy(double overlap) const { return 0.5 * stiffness * overlap * overlap; }
};

}  // namespace mushy::dem
