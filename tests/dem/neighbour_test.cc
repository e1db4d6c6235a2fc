// The Verlet lists find every contact brute force finds, and keep history across rebuilds.
#include <gtest/gtest.h>

#include <set>

#include "dem_service/engine2d/neighbour_list.h"
#include "engine_fixture.h"
#include "support/random.h"

namespace mushy::dem {
namespace {

TEST(NeighbourList, ContainsEveryPairWithinReach) {
  Particles p;
  const std::size_t n = 600;
  p.resize(n);
  Random rng(3);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = rng.uniform(0, 1);
    p.y[i] = rng.uniform(0, 0.5);
    p.b[i] = rng.uniform(0.005, 0.01);
    p.a[i] = p.b[i] * rng.uniform(1, 3);
  }
  WallPolygon wall(testing::box(1.2, 0.6));
  NeighbourList nl;
  const double skin = 0.004;
  nl.build(p, &wall, DiePlanes{}, skin);
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (const auto& e : nl.pairs()) {
    ASSERT_LT(e.i, e.j);
    ASSERT_TRUE(listed.insert({e.i, e.j}).second) << "pair listed twice";
  }
  std::size_t expected = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = p.a[i] + p.a[j] + skin;
      if (std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]) < reach) {
        ++expected;
        ASSERT_TRUE(listed.count({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)}))
            << i << "," << j;
      }
    }
  EXPECT_EQ(listed.size(), expected);
}

TEST(NeighbourList, RebuildKeepsTheHistoryOfTouchingContacts) {
  Particles p;
  p.resize(2);
  p.x = {0.0, 0.015};
  p.y = {0.1, 0.1};
  p.a = {0.01, 0.01};
  p.b = {0.005, 0.005};
  WallPolygon wall(testing::box(1, 1));
  NeighbourList nl;
  nl.build(p, &wall, DiePlanes{}, 0.002);
  ASSERT_EQ(nl.pairs().size(), 1u);
  nl.pairs()[0].touching = true;
  nl.pairs()[0].gamma = 1.25e-6;
  EXPECT_FALSE(nl.needs_rebuild(p, 0.0));
  p.x[1] += 0.0011;  // more than half the skin
  EXPECT_TRUE(nl.needs_rebuild(p, 0.0));
  nl.build(p, &wall, DiePlanes{}, 0.002);
  ASSERT_EQ(nl.pairs().size(), 1u);
  EXPECT_DOUBLE_EQ(nl.pairs()[0].gamma, 1.25e-6);
}

}  // namespace
}  // namespace mushy::dem
