#pragma once
// Small helpers shared by the engine tests: a parameter set with the thesis's materials and
// a way to place a handful of grains by hand.
#include <vector>

#include "dem_service/engine2d/engine.h"

namespace mushy::dem::testing {

inline EngineParams thesis_params() {
  EngineParams p;
  p.shape = GrainShape::kEllipse;
  p.count = 2;
  p.solid_fraction = 0.5;
  p.aspect_ratio = 2.0;
  p.density = 7860.0;  // 0.00786 g/mm³
  p.thickness = 1e-3;
  p.laws = {6.5e10, 1.5e10, 0.0, 0.0};  // 65 MN/mm, 15 MN/mm
  p.friction = 0.1;
  p.wall_friction = 0.1;
  p.liquid = LiquidKind::kNone;
  p.liquid_density = 6900.0;
  p.liquid_viscosity = 8e-3;
  p.mass_scaling = 1e8;
  p.safety = 0.05;
  return p;
}

inline std::vector<Vec2> box(double w, double h) {
  return {{-w / 2, 0}, {w / 2, 0}, {w / 2, h}, {-w / 2, h}};
}

struct Grain {
  Vec2 c;
  double angle, a, b;
  Vec2 v{};
  double omega = 0.0;
};

inline Particles grains(const std::vector<Grain>& g) {
  Particles p;
  p.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    p.x[i] = g[i].c.x;
    p.y[i] = g[i].c.y;
    p.angle[i] = g[i].angle;
    p.a[i] = g[i].a;
    p.b[i] = g[i].b;
    p.vx[i] = g[i].v.x;
    p.vy[i] = g[i].v.y;
    p.omega[i] = g[i].omega;
  }
  return p;
}

inline double kinetic(const Particles& p) {
  double k = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    k += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
         0.5 * p.inertia[i] * p.omega[i] * p.omega[i];
  return k;
}

}  // namespace mushy::dem::testing
