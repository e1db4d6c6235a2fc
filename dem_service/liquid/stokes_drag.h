#pragma once
// Viscous drag of the liquid on a 3D grain [4.24, 4.25]: F_ℓ = (ℓ / 2r) F_vs with the Stokes
// drag of the sphere of the minor radius, F_vs = −c η r v, and ℓ the grain's projected length
// across its motion (ℓ = 2r for a sphere: plain Stokes). c = 6π (Stokes) by default; spec
// section 6 notes the scan reads 4π in [6.5], so it is a parameter. Rotational lift is
// neglected, as in the thesis; the optional viscous moment is [6.6], M = −8π η r³ ω.
#include <numbers>

#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

struct StokesDrag {
  double viscosity = 0.0;                       // η (Pa s)
  double coefficient = 6.0 * std::numbers::pi;  // c in F_vs = −c η r v
  double moment_coefficient = 0.0;              // 8π to apply [6.6]; 0 = off (chapter 4)

  // r: the minor semi-axis; width: ℓ across the velocity.
  Vec3 force(Vec3 v, double r, double width) const {
    return v * (-(width / (2.0 * r)) * coefficient * viscosity * r);  // [4.24, 4.25]
  }
  Vec3 moment(Vec3 omega, double r) const {
    return omega * (-moment_coefficient * viscosity * r * r * r);  // [6.6]
  }
};

}  // namespace mushy::dem3d
