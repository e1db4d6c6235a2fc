// Liquid drag [4.24, 4.25]: a sphere coasting in the liquid slows as m v̇ = −6π η r v; in a
// capsule the drag acts relative to the liquid, which moves with the revolved cavity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

// Issue 13, defect 2: a contact-free sphere at rest in a cavity upset affinely about the axis
// (radii × 5/4, heights × 4/5) is taken up by the liquid within its drag relaxation time
// τ = T/50 and ends at the affine image of where it started, lagging by about τ/T; against a
// liquid at rest it does not move.
TEST(Drag3D, AContactFreeSphereMovesWithTheAffinelyDeformingCavity) {
  for (const bool follows : {true, false}) {
    Engine3DParams p = testing::thesis_params();
    p.liquid = LiquidKind3D::kDrag;
    p.liquid_follows_cavity = follows;
    p.liquid_viscosity = 8e-3;
    const double r = testing::kR, radius = 10 * r, height = 10 * r;
    SphereEngine probe(p);
    probe.place(testing::grains({{{0, 0, 0}}}));
    const double m = probe.particles().mass[0], duration = 2000 * probe.time_step();
    p.liquid_viscosity = m / (6.0 * std::numbers::pi * r * (duration / 50));
    SphereEngine e(p);
    e.set_profile({{0, 0}, {radius, 0}, {radius, height}, {0, height}});
    const Vec3 start{4 * r, 0, 7 * r};
    e.place(testing::grains({{start}}));
    e.advance_profile(
        {{0, 0}, {1.25 * radius, 0}, {1.25 * radius, 0.8 * height}, {0, 0.8 * height}}, duration);
    const Vec3 end = e.particles().position(0), affine{1.25 * start.x, 0, 0.8 * start.z};
    const double error = norm(end - affine) / norm(affine - start);
    std::printf("[ measured ] sphere, liquid %s: off the affine image by %.4f of its path\n",
                follows ? "with the cavity" : "at rest", error);
    if (follows)
      EXPECT_LT(error, 0.05) << end.x << " " << end.y << " " << end.z;
    else
      EXPECT_GT(error, 0.99) << end.x << " " << end.y << " " << end.z;
  }
}

}  // namespace
}  // namespace mushy::dem3d
