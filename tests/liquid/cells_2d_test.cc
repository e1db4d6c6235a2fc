// LiquidCells2D: the triangulation and its maintenance, free surface, the [5.1] field, volume
// constancy, and the pressure forces on a real triangulation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "dem_service/liquid/cells/liquid_cells_2d.h"
#include "tests/liquid/quiet_liquid.h"

namespace mushy::dem::liquid {
namespace {

constexpr double kPi = std::numbers::pi;

struct Grains {
  std::vector<Vec2> x, v;
  std::vector<double> r;
  void add(Vec2 p, double radius) {
    x.push_back(p);
    v.push_back({});
    r.push_back(radius);
  }
};

Grains square_lattice(int n, double d, double radius) {
  Grains g;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) g.add({i * d, j * d}, radius);
  return g;
}

// Rhombus of a hexagonal lattice: every Delaunay triangle equilateral, 2 (k−1)² of them.
Grains hex_rhombus(int k, double d, double radius) {
  Grains g;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) g.add({i * d + 0.5 * j * d, j * d * std::sqrt(3.0) / 2}, radius);
  return g;
}

Grains jittered_lattice(int n, double d, double radius, double amplitude, unsigned seed) {
  Grains g = square_lattice(n, d, radius);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& p : g.x) p += Vec2{u(rng), u(rng)} * d;
  return g;
}

// Hull vertices including collinear ones (monotone chain), independent of CGAL.
std::size_t hull_size(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) < 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) < 0) --k;
    h[k++] = p[i - 1];
  }
  return k - 1;
}

std::set<std::array<int, 3>> keys(const CellMesh<Vec2, 3>& m) {
  std::set<std::array<int, 3>> s;
  for (auto v : m.vertices) {
    std::sort(v.begin(), v.end());
    s.insert(v);
  }
  return s;
}

TEST(LiquidCells2D, SquareLatticeGivesTwoTrianglesPerSquare) {
  const int n = 9;
  const double d = 1e-3;
  Grains g = square_lattice(n, d, 0.45 * d);
  LiquidCells2D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-6);
  EXPECT_EQ(cells.cells().size(), std::size_t(2 * (n - 1) * (n - 1)));
  EXPECT_EQ(cells.totals().holes + cells.totals().exterior, 0u);  // 45°/90°: none degenerate
  EXPECT_NEAR(cells.totals().billet_volume, (n - 1) * (n - 1) * d * d, 1e-15);
  // Liquid: each square holds one whole disc's worth of sectors.
  EXPECT_NEAR(cells.totals().liquid_volume, (n - 1) * (n - 1) * (d * d - kPi * 0.45 * 0.45 * d * d),
              1e-15);
  for (double sf : cells.cells().solid_fraction) EXPECT_GT(sf, 0.0);
  EXPECT_TRUE(cells.stats().rebuilt);
}

TEST(LiquidCells2D, HexagonalRhombusGivesEquilateralCells) {
  const int k = 8;
  const double d = 1e-3;
  Grains g = hex_rhombus(k, d, 0.5 * d);
  LiquidCells2D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-6);
  // The slanted edges are collinear only up to rounding: slivers along them are removed.
  ASSERT_EQ(cells.totals().active(), std::size_t(2 * (k - 1) * (k - 1)));
  EXPECT_EQ(cells.totals().holes, 0u);
  for (const auto& s : cells.cells().shape) {
    if (s.degenerate) continue;
    EXPECT_NEAR(s.size, std::sqrt(3.0) / 4 * d * d, 1e-15);
    EXPECT_NEAR(s.liquid, (std::sqrt(3.0) / 4 - kPi / 8) * d * d, 1e-15);  // touching discs
    for (double l : s.open) EXPECT_NEAR(l, 0.0, 1e-15);
  }
}

TEST(LiquidCells2D, RandomSetsSatisfyEulerAndTheEmptyCircleProperty) {
  for (unsigned seed : {1u, 2u, 3u}) {
    Grains g = jittered_lattice(7, 1.0, 0.3, 0.3, seed);
    LiquidCells2D cells(quiet());
    cells.update(g.x, g.r, g.v, 1e-3);
    const auto& m = cells.cells();
    // T = 2n − 2 − h for a triangulation of n points with h on the hull.
    EXPECT_EQ(m.size(), 2 * g.x.size() - 2 - hull_size(g.x));
    for (const auto& v : m.vertices) {  // brute force: no centre strictly inside a circumcircle
      const Vec2 a = g.x[v[0]], b = g.x[v[1]], c = g.x[v[2]];
      for (std::size_t q = 0; q < g.x.size(); ++q) {
        const Vec2 p = g.x[q];
        const double det = norm2(a - p) * cross(b - p, c - p) + norm2(b - p) * cross(c - p, a - p) +
                           norm2(c - p) * cross(a - p, b - p);
        EXPECT_LE(det, 1e-9) << "centre " << q << " inside a circumcircle";
      }
    }
    // Neighbours are mutual.
    for (std::size_t c = 0; c < m.size(); ++c)
      for (int j = 0; j < 3; ++j)
        if (int k = m.neighbours[c][j]; k >= 0) {
          const auto& back = m.neighbours[k];
          EXPECT_NE(std::find(back.begin(), back.end(), int(c)), back.end());
        }
  }
}

TEST(LiquidCells2D, SliverCellIsRemovedAndEverythingOutsideIsFreeSurface) {
  // A square plus one point just inside its bottom edge: the triangle it makes with the bottom
  // corners has angles < 10° and > 170°.
  Grains g;
  g.add({0, 0}, 0.1);
  g.add({1, 0}, 0.1);
  g.add({1, 1}, 0.1);
  g.add({0, 1}, 0.1);
  g.add({0.5, 0.02}, 0.1);
  LiquidCells2D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  const auto& m = cells.cells();
  int slivers = 0;
  for (std::size_t c = 0; c < m.size(); ++c) {
    auto v = m.vertices[c];
    std::sort(v.begin(), v.end());
    if (v == std::array<int, 3>{0, 1, 4}) {
      ++slivers;
      EXPECT_TRUE(m.shape[c].degenerate);
      EXPECT_EQ(m.status[c], CellStatus::kExterior);
    } else {
      EXPECT_FALSE(m.shape[c].degenerate);
      EXPECT_EQ(m.status[c], CellStatus::kFreeSurface);  // all touch the hull or the sliver
    }
  }
  EXPECT_EQ(slivers, 1);
}

TEST(LiquidCells2D, AlphaShapeAndFloodFillAgreeOnAPackedSquareAndDifferOnANotch) {
  const int n = 10;
  const double d = 1.0;
  Grains square = square_lattice(n, d, 0.48);
  LiquidParameters flood = quiet(), alpha = quiet();
  alpha.free_surface = FreeSurfaceMethod::kAlphaShape;
  alpha.alpha_radius_factor = 2.0;  // alpha radius 0.96 > d/√2 = 0.707: lattice cells kept
  LiquidCells2D a(flood), b(alpha);
  a.update(square.x, square.r, square.v, 1e-3);
  b.update(square.x, square.r, square.v, 1e-3);
  ASSERT_EQ(a.cells().size(), b.cells().size());
  EXPECT_EQ(a.cells().status, b.cells().status);
  std::size_t on_hull = 0;  // no cell is removed, so the free surface is the hull's cells
  for (const auto& nb : a.cells().neighbours) on_hull += std::count(nb.begin(), nb.end(), -1) > 0;
  EXPECT_EQ(a.totals().free_surface, on_hull);
  EXPECT_EQ(a.totals().exterior, 0u);
  // A deep notch: remove a 2 × 4 block from the middle of the top edge.
  Grains notched;
  for (std::size_t i = 0; i < square.x.size(); ++i) {
    const Vec2 p = square.x[i];
    if (p.x > 3.5 && p.x < 5.5 && p.y > 5.5) continue;
    notched.add(p, 0.48);
  }
  a.reset();
  b.reset();
  a.update(notched.x, notched.r, notched.v, 1e-3);
  b.update(notched.x, notched.r, notched.v, 1e-3);
  // Independently: a lattice square keeps its area if its 4 corners remain, half if 3 do
  // (circumradius d/√2 < alpha); anything spanning the bay is wider than alpha.
  auto present = [&](int i, int j) {
    return !(i >= 4 && i <= 5 && j >= 6) && i >= 0 && j >= 0 && i < n && j < n;
  };
  double expected = 0.0;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int corners =
          present(i, j) + present(i + 1, j) + present(i, j + 1) + present(i + 1, j + 1);
      expected += corners == 4 ? 1.0 : corners == 3 ? 0.5 : 0.0;
    }
  EXPECT_NEAR(b.totals().billet_volume, expected * d * d, 1e-9);  // the bay is outside
  EXPECT_GT(a.totals().billet_volume, expected * d * d + 1.0);    // flood fill keeps part
}

TEST(LiquidCells2D, SingleMovingGrainGivesTheOseenFieldAtTheCentroidsOfItsCells) {
  const int k = 15;
  const double d = 2e-4, r = 0.8e-4;  // gaps of 0.4e-4
  Grains g = hex_rhombus(k, d, r);
  const int moving = (k / 2) * k + k / 2;
  const Vec2 vel{3e-3, 1e-3};
  g.v[moving] = vel;
  LiquidParameters p = quiet();
  p.exchange_sweeps = 0;  // the first step before exchange
  LiquidCells2D cells(p);
  cells.update(g.x, g.r, g.v, 1e-6);
  const auto& m = cells.cells();
  const double speed = norm(vel);
  const double den =
      std::log(4 * p.viscosity / (p.density * r * speed)) - 0.57721566490153286 + 0.5;
  int around = 0;
  std::vector<double> first = m.pressure;
  for (std::size_t c = 0; c < m.size(); ++c) {
    const auto& v = m.vertices[c];
    if (std::find(v.begin(), v.end(), moving) == v.end()) {
      EXPECT_EQ(m.pressure[c], 0.0);
      continue;
    }
    ASSERT_EQ(m.status[c], CellStatus::kInterior);
    ++around;
    const Vec2 to = m.shape[c].centroid - g.x[moving];
    const double big_r = norm(to), cos_theta = dot(to, vel) / (big_r * speed);
    EXPECT_NEAR(m.pressure[c], 2 * p.viscosity * speed / den * cos_theta / big_r,
                1e-12 * 2 * p.viscosity * speed / den / big_r);  // [5.1]
  }
  EXPECT_EQ(around, 6);
  // The next step adds the field to last step's pressure [5.1].
  cells.update(g.x, g.r, g.v, 1e-6);
  for (std::size_t c = 0; c < m.size(); ++c) EXPECT_NEAR(m.pressure[c], 2 * first[c], 1e-9);
  // A uniform pressure in every cell around the grain: the [5.7] forces cancel; here the field
  // is antisymmetric, so the grain is pushed back against its motion.
  EXPECT_LT(dot(cells.loads().pressure_force[moving], vel), 0.0);
  EXPECT_LT(dot(cells.loads().drag_force[moving], vel), 0.0);
}

TEST(LiquidCells2D, ExchangeSpreadsThePressureAndFreeSurfaceHoldsAtmospheric) {
  Grains g = hex_rhombus(12, 2e-4, 0.8e-4);
  g.v[6 * 12 + 6] = {5e-3, 0};
  LiquidParameters p = quiet();
  p.atmospheric_pressure = 1e5;
  LiquidCells2D cells(p);
  for (int i = 0; i < 5; ++i) cells.update(g.x, g.r, g.v, 1e-6);
  const auto& m = cells.cells();
  int changed = 0;
  for (std::size_t c = 0; c < m.size(); ++c) {
    if (m.status[c] == CellStatus::kFreeSurface) {
      EXPECT_EQ(m.pressure[c], 1e5);
    }
    const auto& v = m.vertices[c];
    if (m.status[c] == CellStatus::kInterior && m.pressure[c] != 1e5 &&
        std::find(v.begin(), v.end(), 6 * 12 + 6) == v.end())
      ++changed;
  }
  EXPECT_GT(changed, 6);  // the exchange carried pressure beyond the first ring
}

// Per unit time (pressure_time = t_ref > 0): an update over dt = t_ref is the thesis's step; one
// over dt = 3 t_ref equals three of them (the grains held); and the same time in steps of half
// the length gives nearly the same pressures (the forward-Euler error of the rate), where the
// per-step reading doubles them.
TEST(LiquidCells2D, PerTimeIntegrationDoesNotDependOnTheStep) {
  Grains g = hex_rhombus(12, 2e-4, 0.8e-4);
  g.v[6 * 12 + 6] = {5e-3, 0};
  g.v[5 * 12 + 6] = {0, -3e-3};
  const double t_ref = 1e-5;
  LiquidParameters thesis = quiet(), rate = quiet();
  rate.pressure_time = t_ref;
  const auto run = [&](const LiquidParameters& p, double dt, int updates) {
    LiquidCells2D cells(p);
    for (int i = 0; i < updates; ++i) cells.update(g.x, g.r, g.v, dt);
    return cells.cells().pressure;
  };
  const auto reference = run(thesis, 1e-3, 6);
  double peak = 0.0;
  for (double x : reference) peak = std::max(peak, std::abs(x));
  ASSERT_GT(peak, 0.0);
  const auto same = run(rate, t_ref, 6);
  for (std::size_t c = 0; c < same.size(); ++c) EXPECT_EQ(same[c], reference[c]);
  const auto long_steps = run(rate, 3 * t_ref, 2);
  for (std::size_t c = 0; c < long_steps.size(); ++c)
    EXPECT_NEAR(long_steps[c], reference[c], 1e-12 * peak);
  // 6 t_ref in 12 half steps: within 5 % of 6 full ones (measured 2.4 %); per step: 24 %.
  const auto halves = run(rate, t_ref / 2, 12);
  const auto thesis_12 = run(thesis, 1e-3, 12);
  double rate_diff = 0.0, step_diff = 0.0;
  for (std::size_t c = 0; c < halves.size(); ++c) {
    rate_diff = std::max(rate_diff, std::abs(halves[c] - reference[c]));
    step_diff = std::max(step_diff, std::abs(thesis_12[c] - reference[c]));
  }
  std::printf("max |dp| / peak on halving the step: per time %.3f, per step %.3f\n",
              rate_diff / peak, step_diff / peak);
  EXPECT_LT(rate_diff, 0.05 * peak);
  EXPECT_GT(step_diff, 0.15 * peak);
}

TEST(LiquidCells2D, UniformPressureOnTheRingAroundAnInteriorGrainGivesZeroNetForce) {
  // Volume constancy with a uniform compression: every interior cell has the same strain, so
  // the pressure is uniform on the ring around the centre grain.
  Grains g = hex_rhombus(9, 1.0, 0.3);
  LiquidParameters p = quiet();
  p.model = PressureModel::kVolumeConstancy;
  p.bulk_modulus = 1e6;
  p.exchange_sweeps = 0;
  LiquidCells2D cells(p);
  cells.update(g.x, g.r, g.v, 1e-3);
  for (auto& x : g.x) x *= 0.99;  // radii unchanged: every cell's liquid shrinks alike
  cells.update(g.x, g.r, g.v, 1e-3);
  const int centre = 4 * 9 + 4;
  const Vec2 f = cells.loads().pressure_force[centre];
  double magnitude = 0.0;
  const auto& m = cells.cells();
  for (std::size_t c = 0; c < m.size(); ++c)
    for (int j = 0; j < 3; ++j)
      if (m.vertices[c][j] == centre) magnitude += norm(m.shape[c].unit_force[j]) * m.pressure[c];
  EXPECT_GT(magnitude, 1e3);
  EXPECT_LT(norm(f), 1e-9 * magnitude);
}

TEST(LiquidCells2D, VolumeConstancyPushesACompressedCellBack) {
  // Three grains, one cell: compress it; no motion, so only the bulk term acts.
  Grains g;
  g.add({0, 0}, 0.2);
  g.add({1, 0}, 0.2);
  g.add({0.5, 0.9}, 0.2);
  g.add({0.5, -0.9}, 0.2);
  g.add({1.5, 0.9}, 0.2);
  g.add({-0.5, 0.9}, 0.2);  // a small patch: the cell 0–1–2 is interior
  g.add({0.5, 1.8}, 0.2);
  g.add({1.5, -0.9}, 0.2);
  g.add({-0.5, -0.9}, 0.2);
  LiquidParameters p = quiet();
  p.model = PressureModel::kVolumeConstancy;
  p.bulk_modulus = 2e5;
  LiquidCells2D cells(p);
  cells.update(g.x, g.r, g.v, 1e-3);
  auto find_cell = [&](const CellMesh<Vec2, 3>& m) {
    for (std::size_t c = 0; c < m.size(); ++c) {
      auto v = m.vertices[c];
      std::sort(v.begin(), v.end());
      if (v == std::array<int, 3>{0, 1, 2}) return c;
    }
    return std::size_t(-1);
  };
  std::size_t c = find_cell(cells.cells());
  ASSERT_NE(c, std::size_t(-1));
  ASSERT_EQ(cells.cells().status[c], CellStatus::kInterior);
  const double v_ref = cells.cells().shape[c].liquid;
  EXPECT_EQ(cells.cells().pressure[c], 0.0);
  g.x[2].y = 0.85;  // squeeze the cell
  cells.update(g.x, g.r, g.v, 1e-3);
  c = find_cell(cells.cells());
  ASSERT_NE(c, std::size_t(-1));
  const double v_now = cells.cells().shape[c].liquid;
  ASSERT_LT(v_now, v_ref);
  // One exchange sweep mixes the bulk-free flow part only: the bulk term is K ΔV / V_ref.
  EXPECT_NEAR(cells.cells().pressure[c], -p.bulk_modulus * (v_now - v_ref) / v_ref, 1e-6);
  EXPECT_GT(cells.cells().pressure[c], 0.0);
  // The squeezed grain is pushed back out of the cell (up).
  EXPECT_GT(cells.loads().pressure_force[2].y, 0.0);
  // The thesis's model does not respond.
  LiquidCells2D thesis(quiet());
  g.x[2].y = 0.9;
  thesis.update(g.x, g.r, g.v, 1e-3);
  g.x[2].y = 0.85;
  thesis.update(g.x, g.r, g.v, 1e-3);
  for (double pr : thesis.cells().pressure) EXPECT_EQ(pr, 0.0);
}

TEST(LiquidCells2D, MovingPointsGivesTheSameTriangulationAsRebuilding) {
  Grains g = jittered_lattice(20, 1.0, 0.3, 0.2, 11);
  LiquidParameters move = quiet(), rebuild = quiet();
  rebuild.rebuild_every_step = true;
  LiquidCells2D a(move), b(rebuild);
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  std::mt19937 rng(4);
  std::normal_distribution<double> step(0.0, 1.0);
  // Tiny moves (no flips), then larger ones (flips, still in place).
  for (double amplitude : {1e-4, 1e-4, 0.03, 0.03, 0.03}) {
    const auto before = keys(b.cells());
    for (auto& x : g.x) x += Vec2{step(rng), step(rng)} * amplitude;
    a.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    EXPECT_EQ(keys(a.cells()), keys(b.cells()));
    EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
    if (keys(b.cells()) == before) {  // no flip needed: none made
      EXPECT_EQ(a.stats().flips, 0u);
    }
  }
  EXPECT_GT(a.stats().flips_total, 0u);
  EXPECT_EQ(a.stats().rebuilds, 1u);  // only the first update
  EXPECT_EQ(b.stats().rebuilds, 6u);
  // A grain jumping across its neighbours could invert cells: CGAL relocates it, still the
  // same cells, no rebuild.
  g.x[5 * 20 + 5] = g.x[5 * 20 + 7] + Vec2{0.1, 0.05};
  a.update(g.x, g.r, g.v, 1e-3);
  b.update(g.x, g.r, g.v, 1e-3);
  EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
  EXPECT_GE(a.stats().relocated, 1u);
  EXPECT_EQ(keys(a.cells()), keys(b.cells()));
}

// At DEM scale: 10⁴ grains under a compression field plus noise, and a few updates with large
// noise (many flips, inverted cells whose grains are sent back and relocated, hull changes):
// the kept triangulation stays the fresh Delaunay one of the same centres.
TEST(LiquidCells2D, KeptTriangulationOfTenThousandGrainsEqualsAFreshOne) {
  const int side = 100;
  Grains g = jittered_lattice(side, 1.0, 0.4, 0.15, 21);
  LiquidParameters move = quiet(), rebuild = quiet();
  rebuild.rebuild_every_step = true;
  LiquidCells2D a(move), b(rebuild);
  a.update(g.x, g.r, g.v, 1e-3);
  std::mt19937 rng(8);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double centre = 0.5 * (side - 1);
  std::uint64_t relocated = 0;
  for (double amplitude : {1e-3, 1e-3, 1e-3, 0.05, 0.3, 1e-3}) {
    for (auto& x : g.x)
      x += Vec2{x.x - centre, centre - x.y} * (1e-3 / centre) +
           Vec2{noise(rng), noise(rng)} * amplitude;
    a.update(g.x, g.r, g.v, 1e-3);
    b.update(g.x, g.r, g.v, 1e-3);
    ASSERT_EQ(keys(a.cells()), keys(b.cells())) << "noise " << amplitude;
    EXPECT_FALSE(a.stats().rebuilt) << a.stats().rebuild_reason;
    relocated += a.stats().relocated;
    // Neighbours are consistent: the cell across facet j shares the two other vertices.
    const auto& m = a.cells();
    for (std::size_t c = 0; c < m.size(); ++c)
      for (int j = 0; j < 3; ++j) {
        const int nb = m.neighbours[c][j];
        if (nb < 0) continue;
        int shared = 0;
        for (int k = 0; k < 3; ++k)
          for (int l = 0; l < 3; ++l) shared += m.vertices[c][k] == m.vertices[nb][l];
        EXPECT_EQ(shared, 2);
      }
  }
  EXPECT_GT(a.stats().flips_total, 0u);
  EXPECT_GT(relocated, 0u);  // the 0.3 noise inverts cells
  EXPECT_EQ(a.stats().rebuilds, 1u);
}

TEST(LiquidCells2D, PressureIsCarriedOverUnchangedCellsAndAcrossARebuild) {
  Grains g = hex_rhombus(10, 2e-4, 0.8e-4);
  g.v[5 * 10 + 5] = {4e-3, 0};
  LiquidParameters p = quiet();
  LiquidCells2D a(p);
  LiquidParameters pr = p;
  pr.rebuild_every_step = true;
  LiquidCells2D b(pr);
  for (int i = 0; i < 3; ++i) {
    a.update(g.x, g.r, g.v, 1e-6);
    b.update(g.x, g.r, g.v, 1e-6);
  }
  // Same cells, same history: rebuilding (state found by key) equals moving in place.
  ASSERT_EQ(keys(a.cells()), keys(b.cells()));
  double sa = 0, sb = 0;
  for (std::size_t c = 0; c < a.cells().size(); ++c) sa += std::abs(a.cells().pressure[c]);
  for (std::size_t c = 0; c < b.cells().size(); ++c) sb += std::abs(b.cells().pressure[c]);
  EXPECT_GT(sa, 0.0);
  EXPECT_NEAR(sa, sb, 1e-12 * sa);
}

TEST(LiquidCells2D, BadInputIsRefusedWithAMessage) {
  LiquidCells2D cells(quiet());
  Grains g = square_lattice(3, 1.0, 0.3);
  std::vector<double> short_r(g.r.begin(), g.r.end() - 1);
  EXPECT_THROW(cells.update(g.x, short_r, g.v, 1e-3), std::invalid_argument);
  g.r[2] = -1;
  EXPECT_THROW(cells.update(g.x, g.r, g.v, 1e-3), std::invalid_argument);
  g.r[2] = 0.3;
  EXPECT_THROW(cells.update(g.x, g.r, g.v, 0.0), std::invalid_argument);
  Grains dup = g;
  dup.x[3] = dup.x[4];
  try {
    cells.update(dup.x, dup.r, dup.v, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("same centre"), std::string::npos);
  }
  Grains line;
  for (int i = 0; i < 4; ++i) line.add({double(i), 0}, 0.3);
  cells.reset();
  EXPECT_THROW(cells.update(line.x, line.r, line.v, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::dem::liquid
