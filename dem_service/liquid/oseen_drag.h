#pragma once
// Viscous drag of the liquid on an elongated grain, from Lamb's (Oseen) solution for a
// cylinder [2.6]:
//   F = −(L3 / 2αr) · 4π η v / ( ln(4η / (αr ρ |v|)) − E + ½ )   per unit length,
// with L3 the grain's width across its velocity and αr its major semi-axis.
//
// The denominator is ln(4/Re) − E + ½ with Re = αr ρ |v| / η; it falls to zero at
// Re = 4 e^(½ − E) ≈ 3.70 and is negative beyond, where the formula is meaningless. Guard: past
// the case's Reynolds limit the logarithm is frozen at its value at the limit, so the drag keeps
// growing linearly in |v|, stays opposed to v and continuous; every such evaluation is counted
// so a run reports how often its grains left the law's range of validity.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "support/vec2.h"

namespace mushy::dem {

struct OseenDrag {
  static constexpr double kEuler = 0.57721566490153286061;
  // Re at which the denominator vanishes.
  static double singular_reynolds() { return 4.0 * std::exp(0.5 - kEuler); }

  double viscosity = 0.0;       // η (Pa s)
  double density = 0.0;         // ρ_ℓ (kg/m³)
  double reynolds_limit = 1.0;  // guard, must be below singular_reynolds()
  double thickness = 1.0;       // m: the per-length formula times the slice thickness

  // The largest drag per unit speed, |F| / |v|, over every speed and direction (N s/m): the
  // width across is at most the major diameter 2αr, and the denominator is smallest at the
  // Reynolds limit, where the guard freezes it. What the explicit step must resolve: alone the
  // drag is stable for Δt < 2 m / this.
  double max_coefficient() const {
    if (!(viscosity > 0.0)) return 0.0;
    const double denominator = std::log(4.0 / reynolds_limit) - kEuler + 0.5;
    return 4.0 * std::numbers::pi * viscosity / denominator * thickness;
  }

  // Returns the force for velocity v; counts a guard hit in *hits when Re exceeds the limit.
  // major: αr; width: L3, the projected length perpendicular to v.
  Vec2 force(Vec2 v, double major, double width, std::uint64_t* hits) const {
    const double speed = norm(v);
    if (!(speed > 0.0) || viscosity <= 0.0) return {};
    double re = major * density * speed / viscosity;
    if (re > reynolds_limit) {
      re = reynolds_limit;
      if (hits) ++*hits;
    }
    const double denominator = std::log(4.0 / re) - kEuler + 0.5;
    const double per_length = 4.0 * std::numbers::pi * viscosity / denominator;
    return v * (-(width / (2.0 * major)) * per_length * thickness);
  }
};

}  // namespace mushy::dem
