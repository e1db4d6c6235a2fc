#pragma once
// The liquid's action on one grain in isolation (models.md section 6): the pressure field of
// the flow around a moving grain [5.1]/[6.1], the drag [5.5]/[6.5] and the viscous moment
// [5.6]/[6.6]. 2D quantities are per unit length times LiquidParameters::thickness (forces and
// moments; pressures are pressures).
#include <cstdint>

#include "dem_service/liquid/cells/liquid_parameters.h"
#include "dem_service/liquid/cells/vec3.h"
#include "support/vec2.h"

namespace mushy::dem::liquid {

// Euler's constant E of [5.1]/[5.5].
inline constexpr double kEulerGamma = 0.57721566490153286061;

// ln(4η/(ρ r v)) − E + ½ with Re = ρ r v / η frozen at reynolds_limit past it (the same guard as
// oseen_drag.h; the denominator vanishes at Re ≈ 3.70). Counts a guard hit in *hits.
double oseen_denominator(const LiquidParameters& p, double radius, double speed,
                         std::uint64_t* hits);

// [5.1] P(R,Θ) = 2ηv / (ln(4η/(ρ r v)) − E + ½) · cos Θ / R at point x, for a disc of radius r
// at c moving with velocity v; Θ is measured from the direction of motion (P > 0 ahead).
// R is clamped to ≥ r: the field is that of the liquid outside the grain.
double oseen_pressure_2d(const LiquidParameters& p, Vec2 x, Vec2 c, double r, Vec2 v,
                         std::uint64_t* hits);

// [6.1] P(R,Θ) = −(3/2) η r |v| cos Θ / R² (Stokes). The minus sign means Θ is measured from
// the oncoming flow (−v) as seen by the grain; equivalently +(3/2) η r (v·d)/R² with d the unit
// vector from c to x: the pressure is positive ahead of the grain, as in [5.1] and in Stokes'
// solution. R is clamped to ≥ r.
double stokes_pressure_3d(const LiquidParameters& p, Vec3 x, Vec3 c, double r, Vec3 v);

// [5.5] F_f = −2π η v / (ln(4η/(ρ r |v|)) − E + ½), times thickness.
Vec2 drag_force_2d(const LiquidParameters& p, double r, Vec2 v, std::uint64_t* hits);
// [5.6] M_f = −4π η ω r², times thickness.
double viscous_moment_2d(const LiquidParameters& p, double r, double omega);
// [6.5] F_f = −c π η r v with c = drag_coefficient_3d (default 4, the shear part: F_p [6.7] is
// the pressure part).
Vec3 drag_force_3d(const LiquidParameters& p, double r, Vec3 v);
// [6.6] M_f = −8π η r³ ω.
Vec3 viscous_moment_3d(const LiquidParameters& p, double r, Vec3 omega);

}  // namespace mushy::dem::liquid
