// Pressure per interface segment: the increment's mean normal wall force on each segment over
// its area. A single grain pressed on one wall takes its force only from that wall, so its
// momentum change gives the force independently: Σ F dt = m Δv.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::Grain;

constexpr double kRadius = 1e-4;

EngineParams one_disc() {
  EngineParams p = testing::thesis_params();
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.count = 1;
  return p;
}

// Advances `steps` steps with the walls held still; returns the stats.
IncrementStats hold(Engine& e, const std::vector<Vec2>& cavity, int steps) {
  return e.advance(cavity, steps * e.time_step());
}

TEST(SegmentPressure, AGrainOnOneEdgeLoadsOnlyThatSegment) {
  const double side = 1e-3;
  const std::vector<Vec2> cavity = testing::box(side, side);
  Engine e(one_disc());
  // Pressed into the bottom edge (segment 0: node 0 → node 1) by 1 % of its radius.
  e.place(testing::grains({Grain{{0.1e-3, 0.99 * kRadius}, 0.0, kRadius, kRadius}}), cavity);
  const IncrementStats s = hold(e, cavity, 50);
  const std::vector<double> p = e.segment_pressure(s);
  ASSERT_EQ(p.size(), 4u);
  ASSERT_EQ(s.segment_force.size(), 4u);

  const Particles& g = e.particles();
  const double force = g.mass[0] * g.vy[0] / (static_cast<double>(s.steps) * s.time_step);
  EXPECT_GT(force, 0.0);
  EXPECT_NEAR(s.segment_force[0] / force, 1.0, 1e-9);
  EXPECT_NEAR(p[0] / (force / (side * one_disc().thickness)), 1.0, 1e-9);
  for (std::size_t k = 1; k < 4; ++k) EXPECT_EQ(p[k], 0.0) << "segment " << k;
  EXPECT_NEAR(
      std::accumulate(s.segment_force.begin(), s.segment_force.end(), 0.0) / s.mean_wall_force, 1.0,
      1e-12);
  EXPECT_NEAR(g.vx[0], 0.0, 1e-12 * std::abs(g.vy[0]));  // the push is normal to the edge
}

TEST(SegmentPressure, AGrainOnACornerSplitsItsForceBetweenTheTwoSegments) {
  // An L-shaped cavity whose corner 3 points inward: it joins segment 2 and segment 3.
  const double u = 1e-3;
  const std::vector<Vec2> cavity = {{0, 0}, {2 * u, 0}, {2 * u, u}, {u, u}, {u, 2 * u}, {0, 2 * u}};
  Engine e(one_disc());
  const double c = 0.99 * kRadius / std::sqrt(2.0);  // centre on the diagonal, 1 % overlap
  e.place(testing::grains({Grain{{u - c, u - c}, 0.0, kRadius, kRadius}}), cavity);
  const IncrementStats s = hold(e, cavity, 50);
  const std::vector<double> p = e.segment_pressure(s);
  ASSERT_EQ(p.size(), 6u);

  const Particles& g = e.particles();
  const double force =
      g.mass[0] * std::hypot(g.vx[0], g.vy[0]) / (static_cast<double>(s.steps) * s.time_step);
  EXPECT_GT(force, 0.0);
  const double area = u * one_disc().thickness;  // both segments are u long
  EXPECT_NEAR(p[2] / (0.5 * force / area), 1.0, 1e-9);
  EXPECT_NEAR(p[3] / (0.5 * force / area), 1.0, 1e-9);
  for (const std::size_t k : {0u, 1u, 4u, 5u}) EXPECT_EQ(p[k], 0.0) << "segment " << k;
  EXPECT_NEAR((s.segment_force[2] + s.segment_force[3]) / s.mean_wall_force, 1.0, 1e-12);
}

TEST(SegmentPressure, AFreeGrainLoadsNoSegment) {
  const std::vector<Vec2> cavity = testing::box(1e-3, 1e-3);
  Engine e(one_disc());
  e.place(testing::grains({Grain{{0.0, 0.5e-3}, 0.0, kRadius, kRadius}}), cavity);
  const IncrementStats s = hold(e, cavity, 5);
  EXPECT_EQ(s.segment_force, std::vector<double>(4, 0.0));  // free grain: nothing on the walls
  EXPECT_EQ(e.segment_pressure(IncrementStats{}), std::vector<double>{});  // stats without segments
}

}  // namespace
}  // namespace mushy::dem
