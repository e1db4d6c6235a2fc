#pragma once
// Helpers shared by the 3D engine tests: the thesis's materials and grains placed by hand.
#include <vector>

#include "dem_service/engine3d/engine3d.h"

namespace mushy::dem3d::testing {

constexpr double kR = 1.6e-4;  // grain radius (m), the default case's size

inline Engine3DParams thesis_params() {
  Engine3DParams p;
  p.count = 2;
  p.solid_fraction = 0.4;
  p.density = 7860.0;                   // 0.00786 g/mm³
  p.laws = {6.5e10, 1.5e10, 0.0, 0.0};  // 65 MN/mm, 15 MN/mm
  p.friction = 0.1;
  p.wall_friction = 0.1;
  p.mass_scaling = 1e8;
  p.safety = 0.05;
  return p;
}

struct Grain {
  Vec3 c;
  Vec3 v{};
  Vec3 omega{};
  double r = kR;
  Quaternion q{};
  double a = 0.0;  // 0: a sphere (a = r)
};

inline Particles3D grains(const std::vector<Grain>& g) {
  Particles3D p;
  p.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    p.set_position(i, g[i].c);
    p.set_velocity(i, g[i].v);
    p.set_omega(i, g[i].omega);
    p.set_orientation(i, g[i].q);
    p.b[i] = g[i].r;
    p.a[i] = g[i].a > 0.0 ? g[i].a : g[i].r;
  }
  return p;
}

}  // namespace mushy::dem3d::testing
