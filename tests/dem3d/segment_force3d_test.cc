// Per-segment wall forces of the revolved profile (IncrementStats3D::segment_force): a single
// grain pressed against one known segment puts all its force there with the magnitude of the
// contact law (a sphere and a spheroid); a grain on a ring edge splits it half and half between
// the two segments; the segments of a packing pressed against a cylinder wall sum to the
// profile's share of the wall force, and with dies the profile's share and the dies' make the
// whole; the pressure is the force over the frustum's area.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>

#include "fixture3d.h"
#include "support/random.h"

namespace mushy::dem3d {
namespace {

using testing::grains;
using testing::kR;
using testing::thesis_params;
constexpr double r = kR;
constexpr double kStiffness = 6.5e10;  // thesis_params' K_n, linear-spring: F = K_n δ [4.18]

double sum(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}

// The side of a cylinder of radius R in three segments of height h.
std::vector<Vec2> side(double radius, double h) {
  return {{radius, 0}, {radius, h}, {radius, 2 * h}, {radius, 3 * h}};
}

TEST(SegmentForce3D, ASphereOnOneSegmentPutsTheContactLawsForceThere) {
  const double radius = 10 * r, h = 6 * r, delta = 0.01 * r;
  SphereEngine e(thesis_params());
  e.set_profile(side(radius, h));
  // At rest, ρ = R − r + δ: overlap δ with segment 1 only (mid-height); no damping at rest.
  e.place(grains(
      {{{(radius - r + delta) / std::sqrt(2.0), (radius - r + delta) / std::sqrt(2.0), 1.5 * h}}}));
  const IncrementStats3D s = e.run(1);
  ASSERT_EQ(s.segment_force.size(), 3u);
  const double expected = kStiffness * delta;
  std::printf("[ measured ] segment forces %.6e %.6e %.6e N, K_n delta = %.6e N\n",
              s.segment_force[0], s.segment_force[1], s.segment_force[2], expected);
  EXPECT_EQ(s.segment_force[0], 0.0);
  EXPECT_NEAR(s.segment_force[1], expected, 1e-8 * expected);
  EXPECT_EQ(s.segment_force[2], 0.0);
  EXPECT_EQ(s.mean_profile_force, s.segment_force[1]);
  EXPECT_EQ(s.mean_wall_force, s.mean_profile_force);
  // The pressure over the cylinder's band 2π R h.
  const std::vector<double> p = e.segment_pressure(s);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[1], expected / (2 * std::numbers::pi * radius * h), 1e-8 * p[1]);
  EXPECT_EQ(p[0], 0.0);
  // Over two steps the mean is over both (the grain is pushed off, the force falls a little).
  const IncrementStats3D s2 = e.run(2);
  EXPECT_LT(s2.segment_force[1], expected);
  EXPECT_GT(s2.segment_force[1], 0.5 * expected);
}

TEST(SegmentForce3D, ASpheroidOnOneSegmentPutsTheContactLawsForceThere) {
  // Axis along z, so its equator (radius b) touches the cylinder: the same overlap δ.
  Engine3DParams params = thesis_params();
  params.aspect_ratio = 1.5;
  const double radius = 10 * r, h = 6 * r, delta = 0.01 * r;
  SpheroidEngine e(params);
  e.set_profile(side(radius, h));
  testing::Grain g;
  g.c = {0.0, radius - r + delta, 0.5 * h};
  g.a = 1.5 * r;
  e.place(grains({g}));
  const IncrementStats3D s = e.run(1);
  ASSERT_EQ(s.segment_force.size(), 3u);
  const double expected = kStiffness * delta;
  std::printf("[ measured ] spheroid: segment 0 %.6e N, K_n delta = %.6e N\n", s.segment_force[0],
              expected);
  EXPECT_NEAR(s.segment_force[0], expected, 1e-6 * expected);
  EXPECT_EQ(s.segment_force[1], 0.0);
  EXPECT_EQ(s.segment_force[2], 0.0);
}

TEST(SegmentForce3D, ARingEdgeContactSplitsHalfAndHalf) {
  // A neck: the reflex node 3 at (3r, 5r) joins segments 2 and 3; a sphere straight inward of
  // it (ρ = 2r + δ, z = 5r) touches the ring only (it projects off both segments).
  const double delta = 0.02 * r;
  SphereEngine e(thesis_params());
  e.set_profile({{0, 0},
                 {6 * r, 0},
                 {6 * r, 4 * r},
                 {3 * r, 5 * r},
                 {6 * r, 6 * r},
                 {6 * r, 10 * r},
                 {0, 10 * r}});
  ASSERT_TRUE(e.profile().reflex(3));
  e.place(grains({{{0.0, -(2 * r + delta), 5 * r}}}));
  const IncrementStats3D s = e.run(1);
  ASSERT_EQ(s.segment_force.size(), 6u);
  const double expected = kStiffness * delta;
  EXPECT_NEAR(s.mean_profile_force, expected, 1e-8 * expected);
  EXPECT_EQ(s.segment_force[2], 0.5 * s.mean_profile_force);
  EXPECT_EQ(s.segment_force[3], 0.5 * s.mean_profile_force);
  for (const std::size_t k : {0u, 1u, 4u, 5u}) EXPECT_EQ(s.segment_force[k], 0.0) << k;
}

// Spheres on a lattice filling a cylinder, pressed outward by a radial push of their own
// (every grain starts moving away from the axis), settling under gravity against the wall.
Particles3D packing(double radius, double height, std::uint64_t seed) {
  Random rng(seed);
  std::vector<testing::Grain> g;
  const double d = 2.02 * r;
  for (double z = 1.05 * r; z <= height - r; z += d)
    for (double x = -radius; x <= radius; x += d)
      for (double y = -radius; y <= radius; y += d) {
        const double rho = std::hypot(x, y);
        if (rho > radius - 1.02 * r) continue;
        testing::Grain q;
        q.c = {x + rng.uniform(-0.01, 0.01) * r, y, z};
        q.v = rho > 0 ? Vec3{x / rho, y / rho, 0.0} * 0.2 : Vec3{};
        g.push_back(q);
      }
  return grains(g);
}

Engine3DParams damped() {
  Engine3DParams p = thesis_params();
  p.laws = {6.5e10, 1.5e10, 0.3, 0.3};
  p.gravity = {0, 0, -300.0};
  return p;
}

TEST(SegmentForce3D, SegmentsOfAClosedCanSumToTheWallForce) {
  // The profile closes the can (bottom, the side in four bands, top): every wall force is the
  // profile's.
  const double radius = 6 * r, height = 10 * r;
  SphereEngine e(damped());
  e.set_profile({{0, 0},
                 {radius, 0},
                 {radius, 0.25 * height},
                 {radius, 0.5 * height},
                 {radius, 0.75 * height},
                 {radius, height},
                 {0, height}});
  e.place(packing(radius, height, 3));
  e.run(2000);
  const IncrementStats3D s = e.run(2000);
  std::printf("[ measured ] %zu grains: wall %.6e N, profile %.6e N, segments",
              e.particles().size(), s.mean_wall_force, s.mean_profile_force);
  for (const double f : s.segment_force) std::printf(" %.3e", f);
  std::printf("\n");
  ASSERT_EQ(s.segment_force.size(), 6u);
  EXPECT_GT(s.mean_wall_force, 0.0);
  EXPECT_NEAR(sum(s.segment_force), s.mean_wall_force, 1e-12 * s.mean_wall_force);
  EXPECT_NEAR(s.mean_profile_force, s.mean_wall_force, 1e-12 * s.mean_wall_force);
  for (const double f : s.segment_force) EXPECT_GE(f, 0.0);
  // The bottom carries the weight; the side bands are pressed too.
  EXPECT_GT(s.segment_force[0], 0.0);
  EXPECT_GT(s.segment_force[1] + s.segment_force[2] + s.segment_force[3] + s.segment_force[4], 0.0);
  // The bottom's mean normal force balances the weight of the (nearly static) packing.
  double weight = 0.0;
  for (const double m : e.particles().mass) weight += m * 300.0;
  std::printf("[ measured ] bottom %.6e N, weight %.6e N\n", s.segment_force[0], weight);
  EXPECT_NEAR(s.segment_force[0], weight, 0.1 * weight);
}

TEST(SegmentForce3D, WithDiesTheProfileAndTheDiesMakeTheWallForce) {
  // Dies at the ends, the side as the profile in three bands, compressed by the upper die.
  const double radius = 6 * r, height = 10 * r;
  SphereEngine e(damped());
  e.set_dies(0.0, height);
  e.set_profile({{radius, 0}, {radius, height / 3}, {radius, 2 * height / 3}, {radius, height}});
  e.place(packing(radius, height, 5));
  e.run(1500);
  const IncrementStats3D s = e.advance_dies(0.0, 0.78 * height, 2000 * e.time_step());
  const Measures3D m = e.measure();
  std::printf("[ measured ] wall %.6e N, profile %.6e N, upper die %.6e N\n", s.mean_wall_force,
              s.mean_profile_force, s.mean_die_force);
  ASSERT_EQ(s.segment_force.size(), 3u);
  EXPECT_GT(s.mean_profile_force, 0.0);
  EXPECT_NEAR(sum(s.segment_force), s.mean_profile_force, 1e-12 * s.mean_profile_force);
  // The rest of the wall force is the dies': more than the upper die's alone (the lower one
  // carries the weight too), and the profile's share is below the whole.
  EXPECT_LT(s.mean_profile_force, s.mean_wall_force);
  EXPECT_GT(s.mean_wall_force - s.mean_profile_force, s.mean_die_force);
  EXPECT_GT(s.mean_die_force, 0.0);
  EXPECT_GT(m.die_force[0], 0.0);
}

}  // namespace
}  // namespace mushy::dem3d
