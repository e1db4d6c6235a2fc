// The Verlet lists find every contact brute force finds, and keep history across rebuilds.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "dem_service/neighbours/neighbour_list2d.h"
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

// The history merge across rebuilds and the checkpoint reader rely on both lists being sorted
// by key: pairs by (i, j), wall entries by (grain, kind, feature).
TEST(NeighbourList, TheListsComeOutInKeyOrder) {
  Particles p;
  const std::size_t n = 400;
  p.resize(n);
  Random rng(11);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = rng.uniform(-0.29, 0.29);
    p.y[i] = rng.uniform(0.01, 0.29);
    p.b[i] = rng.uniform(0.005, 0.01);
    p.a[i] = p.b[i] * rng.uniform(1, 2);
  }
  WallPolygon wall(testing::box(0.6, 0.3));
  NeighbourList nl;
  nl.build(p, &wall, DiePlanes(0.0, 0.3), 0.004);
  ASSERT_GT(nl.pairs().size(), 100u);
  ASSERT_GT(nl.walls().size(), 20u);
  for (std::size_t k = 1; k < nl.pairs().size(); ++k) {
    const PairEntry &l = nl.pairs()[k - 1], &r = nl.pairs()[k];
    ASSERT_TRUE(l.i < r.i || (l.i == r.i && l.j < r.j)) << k;
  }
  bool planes = false;
  for (std::size_t k = 1; k < nl.walls().size(); ++k) {
    const WallEntry &l = nl.walls()[k - 1], &r = nl.walls()[k];
    const auto key = [](const WallEntry& w) { return std::tuple(w.grain, w.kind, w.feature); };
    ASSERT_LT(key(l), key(r)) << k;
    planes |= r.kind == WallKind::kPlane;
  }
  EXPECT_TRUE(planes);
}

// Grains so spread out that the cell grid is coarsened still find all their close partners.
TEST(NeighbourList, SparseGrainsFindTheirPartners) {
  Particles p;
  p.resize(6);
  p.x = {0.0, 0.015, 500.0, 500.0, -300.0, 800.0};
  p.y = {0.0, 0.0, 200.0, 200.019, 100.0, 0.0};
  p.a = std::vector<double>(6, 0.01);
  p.b = std::vector<double>(6, 0.005);
  NeighbourList nl;
  nl.build(p, nullptr, DiePlanes{}, 0.002);
  ASSERT_EQ(nl.pairs().size(), 2u);
  EXPECT_EQ(nl.pairs()[0].i, 0u);
  EXPECT_EQ(nl.pairs()[0].j, 1u);
  EXPECT_EQ(nl.pairs()[1].i, 2u);
  EXPECT_EQ(nl.pairs()[1].j, 3u);
}

// A checkpoint of the list reads back to the same entries; one whose pairs are out of order,
// or that names a wall node the wall does not have, is refused.
TEST(NeighbourList, TheCheckpointRoundTripsAndIsChecked) {
  Particles p;
  p.resize(3);
  p.x = {0.0, 0.015, 0.03};
  p.y = {0.011, 0.011, 0.011};
  p.a = {0.01, 0.01, 0.01};
  p.b = {0.005, 0.005, 0.005};
  WallPolygon wall(testing::box(1, 1));
  NeighbourList nl;
  nl.build(p, &wall, DiePlanes{}, 0.002);
  ASSERT_EQ(nl.pairs().size(), 2u);
  nl.pairs()[1].touching = true;
  nl.pairs()[1].gamma = -3.5e-7;
  nl.pairs()[1].warm = 0.25;
  const auto reader = [](const NeighbourList& list) {
    StateWriter w;
    w.begin_section("neighbours");
    list.write(w);
    w.end_section();
    return StateFile::parse(w.bytes(), "memory").section("neighbours");
  };
  StateReader r = reader(nl);
  NeighbourList back;
  back.read(r, p.size(), wall.size(), 0);
  r.expect_end();
  ASSERT_EQ(back.pairs().size(), 2u);
  EXPECT_EQ(back.pairs()[1].gamma, -3.5e-7);
  EXPECT_EQ(back.pairs()[1].warm, 0.25);
  EXPECT_TRUE(std::isnan(back.pairs()[0].warm));
  EXPECT_EQ(back.walls().size(), nl.walls().size());
  EXPECT_EQ(back.builds(), nl.builds());
  EXPECT_FALSE(back.needs_rebuild(p, 0.0));

  StateReader small = reader(nl);
  EXPECT_THROW(back.read(small, p.size(), 0, 0), std::invalid_argument);  // no wall edges
  EXPECT_EQ(back.pairs().size(), 2u) << "a failed read leaves the list as it was";
  std::swap(nl.pairs()[0], nl.pairs()[1]);
  StateReader unsorted = reader(nl);
  EXPECT_THROW(back.read(unsorted, p.size(), wall.size(), 0), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::dem
