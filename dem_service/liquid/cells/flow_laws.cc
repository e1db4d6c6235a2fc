#include "dem_service/liquid/cells/flow_laws.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mushy::dem::liquid {

namespace {
double length(Vec2 a) {
  return std::sqrt(norm2(a));
}
}  // namespace

double oseen_denominator(const LiquidParameters& p, double radius, double speed,
                         std::uint64_t* hits) {
  double re = p.density * radius * speed / p.viscosity;
  if (re > p.reynolds_limit) {
    re = p.reynolds_limit;
    if (hits) ++*hits;
  }
  return std::log(4.0 / re) - kEulerGamma + 0.5;
}

double oseen_pressure_2d(const LiquidParameters& p, Vec2 x, Vec2 c, double r, Vec2 v,
                         std::uint64_t* hits) {
  const double speed = length(v);
  if (!(speed > 0.0) || !(p.viscosity > 0.0)) return 0.0;
  const Vec2 d = x - c;
  const double dist = length(d);
  if (!(dist > 0.0)) return 0.0;
  const double cos_theta = dot(d, v) / (dist * speed);
  const double big_r = std::max(dist, r);
  return 2.0 * p.viscosity * speed / oseen_denominator(p, r, speed, hits) * cos_theta / big_r;
}

double stokes_pressure_3d(const LiquidParameters& p, Vec3 x, Vec3 c, double r, Vec3 v) {
  const double speed = norm(v);
  if (!(speed > 0.0)) return 0.0;
  const Vec3 d = x - c;
  const double dist = norm(d);
  if (!(dist > 0.0)) return 0.0;
  // cos Θ from the oncoming flow −v: cos Θ = −(d·v)/(|d||v|).
  const double cos_theta = -dot(d, v) / (dist * speed);
  const double big_r = std::max(dist, r);
  return -1.5 * p.viscosity * r * speed * cos_theta / (big_r * big_r);
}

Vec2 drag_force_2d(const LiquidParameters& p, double r, Vec2 v, std::uint64_t* hits) {
  const double speed = length(v);
  if (!(speed > 0.0) || !(p.viscosity > 0.0)) return {};
  return v * (-2.0 * std::numbers::pi * p.viscosity / oseen_denominator(p, r, speed, hits) *
              p.thickness);
}

double viscous_moment_2d(const LiquidParameters& p, double r, double omega) {
  return -4.0 * std::numbers::pi * p.viscosity * omega * r * r * p.thickness;
}

Vec3 drag_force_3d(const LiquidParameters& p, double r, Vec3 v) {
  return v * (-p.drag_coefficient_3d * std::numbers::pi * p.viscosity * r);
}

Vec3 viscous_moment_3d(const LiquidParameters& p, double r, Vec3 omega) {
  return omega * (-8.0 * std::numbers::pi * p.viscosity * r * r * r);
}

}  // namespace mushy::dem::liquid
