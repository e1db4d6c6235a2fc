// The interface polygon the grains see, moving between FEM increments.
#include <gtest/gtest.h>

#include "dem_service/walls/wall_polygon.h"
#include "engine_fixture.h"

namespace mushy::dem {
namespace {

TEST(WallPolygon, InterpolatesLinearlyAndEndsExactlyAtTheTarget) {
  WallPolygon w(testing::box(2, 2));
  const std::vector<Vec2> target = testing::box(2.5, 1.6);
  w.begin_motion(target, 1.0, 0.5);
  w.move_to(1.25);
  EXPECT_NEAR(w.node(2).x, 1.125, 1e-15);
  EXPECT_NEAR(w.node(2).y, 1.8, 1e-15);
  EXPECT_NEAR(w.node_velocity(2).y, -0.8, 1e-12);
  EXPECT_NEAR(w.edge_velocity(1, {1.125, 0.9}).x, 0.5, 1e-12);
  w.end_motion();
  EXPECT_EQ(w.nodes(), target);
  EXPECT_NEAR(w.area(), 4.0, 1e-12);
}

TEST(WallPolygon, RejectsClockwiseOrDegeneratePolygons) {
  std::vector<Vec2> cw = testing::box(1, 1);
  std::reverse(cw.begin(), cw.end());
  EXPECT_THROW(WallPolygon{cw}, std::invalid_argument);
  EXPECT_THROW(WallPolygon({{0, 0}, {1, 0}}), std::invalid_argument);
}

TEST(WallPolygon, InwardNormalsAndReflexCorners) {
  // An L-shaped cavity: one corner points into it.
  WallPolygon w({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  EXPECT_NEAR(w.inward_normal(0).y, 1.0, 1e-15);
  int reflex = 0;
  for (std::size_t i = 0; i < w.size(); ++i) reflex += w.reflex(i);
  EXPECT_EQ(reflex, 1);
  EXPECT_TRUE(w.reflex(3));
  EXPECT_TRUE(w.contains({0.5, 1.5}));
  EXPECT_FALSE(w.contains({1.5, 1.5}));
}

}  // namespace
}  // namespace mushy::dem
