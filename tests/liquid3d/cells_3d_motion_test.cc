// LiquidCells3D moving its tetrahedralisation with the grains: the cells moved (in place, checked
// exactly, relocated or verified with flips) are the ones a rebuild gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem_service/liquid/cells/cell_geometry.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/liquid/cells/liquid_cells_3d.h"
#include "dem_service/liquid/cells/pressure_exchange.h"
#include "tests/liquid3d/cells_3d_fixtures.h"

namespace mushy::dem::liquid {
namespace {

using namespace test3d;

TEST(LiquidCells3D, MovingPointsGivesTheSameCellsAsRebuilding) {
  Grains g = jittered_lattice(8, 1.0, 0.3, 0.2, 11);
  LiquidParameters move = quiet(), rebuild = quiet();
  rebuild.rebuild_every_step = true;
  LiquidCells3DOptions relocate, exact, margins;
  relocate.topology = exact.topology = margins.topology = TopologyUpdate3D::kMargins;
  relocate.rebuild_fraction = relocate.check_fraction = 1.0;  // never rebuild here
  exact.rebuild_fraction = exact.check_fraction = 1.0;
  exact.use_margins = false;
  LiquidCells3D a(move, relocate), b(rebuild, margins), c(move, exact);
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  c.update(g.x, g.r, g.v, 1e-3);
  EXPECT_GT(a.motion_stats().min_margin, 0.0);
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 1.0);
  // Tiny moves (within the margins of most grains), then larger ones (relocations).
  int unchanged_steps = 0;
  for (double amplitude : {1e-6, 1e-6, 1e-4, 0.02, 0.02, 0.02}) {
    const auto before = keys(b.cells());
    for (auto& x : g.x) x += Vec3{step(rng), step(rng), step(rng)} * amplitude;
    a.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    c.update(g.x, g.r, g.v, 1e-3);
    EXPECT_EQ(keys(a.cells()), keys(b.cells()));
    EXPECT_EQ(keys(c.cells()), keys(b.cells()));
    EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
    if (keys(b.cells()) == before) {  // no flip needed: none made
      ++unchanged_steps;
      EXPECT_EQ(a.motion_stats().relocated, 0u);
      EXPECT_EQ(c.motion_stats().relocated, 0u);
    }
    // Same cells, same liquid: the volumes agree.
    EXPECT_NEAR(a.totals().billet_volume, b.totals().billet_volume, 1e-9);
  }
  EXPECT_GE(unchanged_steps, 2);
  EXPECT_GT(a.motion_stats().relocated_total, 0u);
  EXPECT_GT(a.motion_stats().past_margin_total, 0u);
  EXPECT_EQ(a.stats().rebuilds, 1u);
  EXPECT_EQ(b.stats().rebuilds, 7u);
  // A grain jumping across its neighbours: relocated, still the same cells, no rebuild.
  g.x[3 * 64 + 3 * 8 + 3] = g.x[3 * 64 + 3 * 8 + 5] + Vec3{0.1, 0.05, 0.02};
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
  EXPECT_GE(a.motion_stats().relocated, 1u);
  EXPECT_EQ(keys(a.cells()), keys(b.cells()));
  // Moving many grains far: with the default rebuild_fraction it is rebuilt; relocating them all
  // gives the same cells.
  LiquidCells3D d(move, margins);
  d.update(g.x, g.r, g.v, 1e-3);
  for (auto& x : g.x) x += Vec3{step(rng), step(rng), step(rng)} * 0.2;
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  d.update(g.x, g.r, g.v, 1e-3);
  EXPECT_FALSE(a.stats().rebuilt);
  EXPECT_TRUE(d.stats().rebuilt);
  EXPECT_EQ(keys(a.cells()), keys(b.cells()));
  EXPECT_EQ(keys(d.cells()), keys(b.cells()));
}

TEST(LiquidCells3D, ARandomWalkKeepsTheDelaunayCellsStepAfterStep) {
  // Many small steps, as in a DEM run: the margins, the exact checks and the relocations
  // together must give the Delaunay cells at every step.
  Grains g = jittered_lattice(7, 1.0, 0.3, 0.25, 21);
  LiquidParameters rebuild = quiet();
  rebuild.rebuild_every_step = true;
  LiquidCells3DOptions relocate, margins;
  relocate.topology = margins.topology = TopologyUpdate3D::kMargins;
  relocate.rebuild_fraction = relocate.check_fraction = 1.0;  // 0.002 d steps change ~30 cells
  LiquidCells3D a(quiet(), relocate), b(rebuild, margins), gentle(quiet(), margins);
  gentle.update(g.x, g.r, g.v, 1e-3);
  std::mt19937 rng(8);
  std::normal_distribution<double> step(0.0, 1.0);
  std::uint64_t quiet_steps = 0;
  for (int i = 0; i < 60; ++i) {
    for (auto& x : g.x) x += Vec3{step(rng), step(rng), step(rng)} * 2e-3;
    a.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    ASSERT_EQ(keys(a.cells()), keys(b.cells())) << "step " << i;
    quiet_steps += a.motion_stats().past_margin == 0;
  }
  EXPECT_EQ(a.stats().rebuilds, 1u);
  EXPECT_GT(a.motion_stats().relocated_total, 0u);  // the topology did change on the way
  EXPECT_GT(a.motion_stats().past_margin_total, a.motion_stats().relocated_total);
  RecordProperty("steps_without_checks", static_cast<int>(quiet_steps));
  // Steps of 1e-5 d (still far more than a DEM step): the default options never rebuild, and
  // a step in which the Delaunay cells do not change relocates nothing.
  gentle.reset();
  gentle.update(g.x, g.r, g.v, 1e-3);
  int unchanged = 0;
  for (int i = 0; i < 20; ++i) {
    const auto before = keys(b.cells());
    for (auto& x : g.x) x += Vec3{step(rng), step(rng), step(rng)} * 1e-5;
    gentle.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    ASSERT_EQ(keys(gentle.cells()), keys(b.cells())) << "gentle step " << i;
    if (keys(b.cells()) == before) {
      ++unchanged;
      EXPECT_EQ(gentle.motion_stats().relocated, 0u);
    }
  }
  EXPECT_GT(unchanged, 10);
  EXPECT_EQ(gentle.stats().rebuilds, 1u);
}

// kVerify's cells: those of a rebuild at every step, except hull slivers whose circumsphere
// reaches the far bounding points (circumradius ~1e3 × the grains' extent), which must be
// degenerate (removed) in both.
std::set<std::array<int, 4>> well_shaped_keys(const LiquidCells3D& cells, double max_radius) {
  std::set<std::array<int, 4>> s;
  const auto& m = cells.cells();
  for (std::size_t c = 0; c < m.size(); ++c) {
    if (m.shape[c].circumradius > max_radius) {
      EXPECT_FALSE(is_active(m.status[c]))
          << "a huge active cell: circumradius " << m.shape[c].circumradius << " size "
          << m.shape[c].size << " degenerate " << m.shape[c].degenerate;
      continue;
    }
    auto v = m.vertices[c];
    std::sort(v.begin(), v.end());
    s.insert(v);
  }
  return s;
}

TEST(LiquidCells3D, VerifiedCellsFollowARandomWalkWithFlipsAndAreTheRebuiltOnes) {
  Grains g = jittered_lattice(7, 1.0, 0.3, 0.25, 21);
  LiquidParameters rebuild = quiet();
  rebuild.rebuild_every_step = true;
  LiquidCells3DOptions verify, relocate_only;  // kVerify is the default
  ASSERT_EQ(verify.topology, TopologyUpdate3D::kVerify);
  verify.rebuild_fraction = relocate_only.rebuild_fraction = 1.0;
  relocate_only.flip_repair = false;
  LiquidCells3D a(quiet(), verify), r(quiet(), relocate_only), b(rebuild);
  a.update(g.x, g.r, g.v, 1e-3);
  r.update(g.x, g.r, g.v, 1e-3);
  std::mt19937 rng(8);
  std::normal_distribution<double> step(0.0, 1.0);
  // Lattice spacing 1, bounding points ~3500 away: a circumsphere of radius < 1000 cannot reach
  // them (flat hull cells of radius ~100 exist and pass the height-ratio bounds).
  const double big = 1000.0;
  std::uint64_t quiet_steps = 0;
  for (int i = 0; i < 60; ++i) {
    const double amplitude = i < 50 ? 2e-3 : 0.05;  // DEM-like steps, then far larger ones
    for (auto& x : g.x) x += Vec3{step(rng), step(rng), step(rng)} * amplitude;
    a.update(g.x, g.r, g.v, 1e-3);
    r.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    ASSERT_EQ(well_shaped_keys(a, big), well_shaped_keys(b, big)) << "step " << i;
    ASSERT_EQ(well_shaped_keys(r, big), well_shaped_keys(b, big)) << "step " << i;
    ASSERT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
    quiet_steps += a.motion_stats().failed_predicates == 0;
    EXPECT_GE(a.motion_stats().verify_passes, 1u);
  }
  EXPECT_EQ(a.stats().rebuilds, 1u);
  EXPECT_EQ(r.stats().rebuilds, 1u);
  EXPECT_GT(a.stats().flips_total, 0u);  // the topology did change, by flips
  EXPECT_EQ(r.stats().flips_total, 0u);  // ... or by relocations
  EXPECT_GT(r.motion_stats().relocated_total, 0u);
  EXPECT_LT(a.motion_stats().relocated_total, r.motion_stats().relocated_total);
  RecordProperty("steps_without_failed_predicates", static_cast<int>(quiet_steps));
  // Far moves of one grain (across its neighbours) and of all: still no rebuild.
  g.x[3 * 49 + 3 * 7 + 3] = g.x[3 * 49 + 3 * 7 + 5] + Vec3{0.1, 0.05, 0.02};
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
  EXPECT_EQ(well_shaped_keys(a, big), well_shaped_keys(b, big));
}

TEST(LiquidCells3D, VerifiedCellsOfAnExactLatticeNeedNoRepairWhileItStaysPut) {
  // A cubic lattice is cospherical everywhere (8 corners per cube): margins are zero there,
  // the exact predicates (ON_BOUNDARY is not a failure) pass and nothing is redone.
  Grains g = cubic_lattice(5, 1.0, 0.3);
  LiquidCells3D a(quiet());
  for (int i = 0; i < 3; ++i) a.update(g.x, g.r, g.v, 1e-3);
  EXPECT_EQ(a.stats().rebuilds, 1u);
  EXPECT_EQ(a.motion_stats().failed_predicates, 0u);
  EXPECT_EQ(a.stats().flips_total + a.motion_stats().relocated_total, 0u);
  double volume = 0.0;
  for (std::size_t c = 0; c < a.cells().size(); ++c) volume += a.cells().shape[c].size;
  EXPECT_NEAR(volume, 64.0, 1e-9);  // the 4³ cubes, no more (the bounding points' cells are out)
}

// The billet-wide bulk term: a block stretched by 1 % about its centre gains liquid L > L0, so
// every active cell gets −K_g (L − L0)/L0; its forces cancel on the grains inside and pull the
// outer ones inwards. A cavitation bound caps the suction.

}  // namespace
}  // namespace mushy::dem::liquid
