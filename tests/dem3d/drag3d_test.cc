// Liquid drag [4.24, 4.25]: a sphere coasting in the liquid slows as m v̇ = −6π η r v.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fixture3d.h"

namespace mushy::dem3d {
namespace {

TEST(Drag3D, ACoastingSphereDecaysAtTheStokesRate) {
  Engine3DParams p = testing::thesis_params();
  p.liquid = LiquidKind3D::kDrag;
  p.liquid_viscosity = 8e-3;  // 8 mPa s
  SphereEngine probe(p);
  probe.place(testing::grains({{{0, 0, 0}}}));
  const double m = probe.particles().mass[0], r = testing::kR;
  const double tau = m / (6.0 * std::numbers::pi * 8e-3 * r);
  // Scale the viscosity so the decay takes ~2000 steps.
  p.liquid_viscosity *= tau / (2000 * probe.time_step());
  SphereEngine e(p);
  e.place(testing::grains({{{0, 0, 0}, {1e-3, -2e-3, 0.5e-3}}}));
  const double t_decay = m / (6.0 * std::numbers::pi * p.liquid_viscosity * r);
  const double v0 = norm(e.particles().velocity(0));
  e.run(2000);
  const double expected = v0 * std::exp(-e.time() / t_decay);
  EXPECT_NEAR(norm(e.particles().velocity(0)) / expected, 1.0, 1e-3);
  // Straight line: the drag is along the velocity.
  EXPECT_NEAR(e.particles().vy[0] / e.particles().vx[0], -2.0, 1e-12);
  // The energy lost is the drag's dissipation.
  const double ke = 0.5 * m * v0 * v0;
  EXPECT_NEAR((ke - e.measure().kinetic_energy) / ke, e.dissipated() / ke, 2e-3);
}

}  // namespace
}  // namespace mushy::dem3d
