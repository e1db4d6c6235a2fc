// Verlet lists from linked cells: exactly the pairs a brute-force search finds, and the contact
// history of touching pairs and wall contacts carried across rebuilds.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "dem_service/neighbours/neighbour_list3d.h"
#include "fixture3d.h"
#include "support/random.h"

namespace mushy::dem3d {
namespace {

Particles3D random_grains(std::size_t n, double box, std::uint64_t seed) {
  Random rng(seed);
  Particles3D p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.set_position(i, {rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)});
    p.b[i] = rng.uniform(0.5, 1.0);
    p.a[i] = p.b[i] * rng.uniform(1.0, 1.7);
  }
  return p;
}

TEST(Neighbours3D, TheListIsExactlyTheBruteForcePairs) {
  const Particles3D p = random_grains(800, 20.0, 3);
  const double skin = 0.3;
  NeighbourList3D list;
  list.build(p, nullptr, DiePlanes3D(0.5, 19.5), skin);
  std::set<std::pair<std::uint32_t, std::uint32_t>> got, want;
  for (const auto& e : list.pairs()) {
    EXPECT_LT(e.i, e.j);
    got.insert({e.i, e.j});
  }
  EXPECT_EQ(got.size(), list.pairs().size()) << "a pair was listed twice";
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j)
      if (norm(p.position(j) - p.position(i)) < p.bounding_radius(i) + p.bounding_radius(j) + skin)
        want.insert({i, j});
  EXPECT_EQ(got, want);
  std::size_t planes = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    planes += (p.z[i] - 0.5 < p.bounding_radius(i) + skin) +
              (19.5 - p.z[i] < p.bounding_radius(i) + skin);
  EXPECT_EQ(list.walls().size(), planes);
}

TEST(Neighbours3D, HistoryOfTouchingContactsSurvivesARebuild) {
  Particles3D p = random_grains(300, 10.0, 5);
  NeighbourList3D list;
  const DiePlanes3D dies(0.0, 10.0);
  list.build(p, nullptr, dies, 0.5);
  ASSERT_GT(list.pairs().size(), 10u);
  ASSERT_GT(list.walls().size(), 2u);
  // Mark every third pair as touching with a distinct spring; every other one not touching
  // but with a stale spring that must not come back.
  for (std::size_t k = 0; k < list.pairs().size(); ++k) {
    auto& e = list.pairs()[k];
    e.touching = k % 3 == 0;
    e.gamma = {double(e.i), double(e.j), 1.0};
  }
  list.walls()[1].touching = true;
  list.walls()[1].gamma = {7, 8, 9};
  const auto w1 = list.walls()[1];
  const auto before = list.pairs();
  for (std::size_t i = 0; i < p.size(); ++i) p.x[i] += 1e-3 * double(i % 7);  // a little motion
  list.build(p, nullptr, dies, 0.5);
  std::size_t carried = 0;
  for (const auto& e : list.pairs())
    for (const auto& b : before)
      if (b.i == e.i && b.j == e.j) {
        if (b.touching) {
          EXPECT_EQ(e.gamma, b.gamma);
          EXPECT_TRUE(e.touching);
          ++carried;
        } else {
          EXPECT_EQ(e.gamma, Vec3{});
        }
      }
  EXPECT_GT(carried, 3u);
  bool wall_found = false;
  for (const auto& w : list.walls())
    if (w.grain == w1.grain && w.feature == w1.feature && w.kind == w1.kind) {
      EXPECT_EQ(w.gamma, w1.gamma);
      wall_found = true;
    }
  EXPECT_TRUE(wall_found);
}

}  // namespace
}  // namespace mushy::dem3d
