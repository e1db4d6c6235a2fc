// LiquidCells3D: the tetrahedralisation and its maintenance, degenerate cells and the free
// surface, the [6.1] field, the exchange rule, the [6.7] forces, sector volumes, volume
// constancy.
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

TEST(LiquidCells3D, BccBlockGivesTwelveCongruentTetrahedraPerCube) {
  const int m = 4;
  const double d = 1e-3, r = 0.3e-3;
  Grains g = bcc_block(m, d, r);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-6);
  const auto& mesh = cells.cells();
  EXPECT_EQ(mesh.size(), std::size_t(12 * m * m * m));
  for (const auto& s : mesh.shape) {
    EXPECT_NEAR(s.size, d * d * d / 12, 1e-12 * d * d * d);
    EXPECT_FALSE(s.degenerate);
  }
  EXPECT_EQ(cells.totals().holes + cells.totals().exterior, 0u);
  EXPECT_NEAR(cells.totals().billet_volume, m * m * m * d * d * d, 1e-12 * d * d * d);
  // Solid: 2 m³ whole spheres (the corners' solid angles inside the block add up to m³ spheres,
  // the centres are inside); sectors never overlap at r = 0.3 d.
  const double solid = 2.0 * m * m * m * 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(cells.totals().liquid_volume, m * m * m * d * d * d - solid, 1e-12 * d * d * d);
  EXPECT_NEAR(cells.liquid_fraction(), 1.0 - solid / (m * m * m * d * d * d), 1e-12);
  EXPECT_EQ(cells.liquid_cells(), mesh.size());
  // Every centre grain is in 24 cells (12 m³ cells × 4 vertices over 2 m³ grains, the corners
  // on the boundary in fewer; the inner centres in exactly 24).
  int star = 0;
  for (const auto& v : mesh.vertices)
    star += std::count(v.begin(), v.end(), bcc_centre(m, 1, 2, 1));
  EXPECT_EQ(star, 24);
  // Nothing removed: the free surface is exactly the cells with a hull facet.
  std::size_t on_hull = 0;
  for (const auto& nb : mesh.neighbours) on_hull += std::count(nb.begin(), nb.end(), -1) > 0;
  EXPECT_EQ(cells.totals().free_surface, on_hull);
  EXPECT_EQ(on_hull, std::size_t(6 * 2 * m * m));  // two per boundary square
}

TEST(LiquidCells3D, CubicLatticeFillsItsCubesAndHoldsOneSpherePerCube) {
  const int n = 5;
  const double d = 1.0, r = 0.4;
  Grains g = cubic_lattice(n, d, r);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  const int cubes = (n - 1) * (n - 1) * (n - 1);
  // Cospherical cubes: CGAL's symbolic perturbation splits each into 5 or 6 tetrahedra, none
  // flat (height ratios of these splits are within [0.1, 10]).
  EXPECT_GE(cells.cells().size(), std::size_t(5 * cubes));
  EXPECT_LE(cells.cells().size(), std::size_t(6 * cubes));
  EXPECT_EQ(cells.totals().holes + cells.totals().exterior, 0u);
  EXPECT_NEAR(cells.totals().billet_volume, cubes, 1e-9);
  EXPECT_NEAR(cells.totals().liquid_volume, cubes * (1.0 - 4.0 / 3.0 * kPi * r * r * r), 1e-9);
}

TEST(LiquidCells3D, RandomSetsAreDelaunayWithMutualNeighbours) {
  for (unsigned seed : {1u, 2u}) {
    Grains g = jittered_lattice(5, 1.0, 0.3, 0.3, seed);
    LiquidCells3D cells(quiet());
    cells.update(g.x, g.r, g.v, 1e-3);
    const auto& m = cells.cells();
    double volume = 0.0;
    for (std::size_t c = 0; c < m.size(); ++c) {
      const auto& v = m.vertices[c];
      const Vec3 a = g.x[v[0]], b = g.x[v[1]], q = g.x[v[2]], e = g.x[v[3]];
      const double o = det3(b - a, q - a, e - a);
      ASSERT_GT(o, 0.0);  // positively oriented
      volume += m.shape[c].size;
      // Brute force: no centre strictly inside the circumsphere.
      const Vec3 u = b - a, w = q - a, z = e - a;
      const Vec3 centre =
          a + (cross(w, z) * norm2(u) + cross(z, u) * norm2(w) + cross(u, w) * norm2(z)) /
                  (2.0 * det3(u, w, z));
      const double radius = norm(a - centre);
      for (std::size_t k = 0; k < g.x.size(); ++k)
        EXPECT_GE(norm(g.x[k] - centre), radius * (1 - 1e-9))
            << "centre " << k << " inside a circumsphere";
      for (int j = 0; j < 4; ++j)
        if (int k = m.neighbours[c][j]; k >= 0) {
          const auto& back = m.neighbours[k];
          EXPECT_NE(std::find(back.begin(), back.end(), int(c)), back.end());
          // The shared facet: all of c's vertices but v[j] are in k.
          for (int i = 0; i < 4; ++i)
            if (i != j) {
              EXPECT_NE(std::find(m.vertices[k].begin(), m.vertices[k].end(), v[i]),
                        m.vertices[k].end());
            }
        }
    }
    EXPECT_GT(volume, 0.0);
  }
}

// Equilateral base of side 1 at z = 0, apex above its centroid at height h.
std::array<Vec3, 4> pyramid(double h) {
  return {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0.5, std::sqrt(3.0) / 2, 0},
          Vec3{0.5, std::sqrt(3.0) / 6, h}};
}
// The apex height over the base relative to the regular tetrahedron of equal volume,
// independently: V = (√3/4) h / 3, regular edge a = (6√2 V)^(1/3), height a √(2/3).
double base_ratio(double h) {
  const double v = std::sqrt(3.0) / 4 * h / 3;
  return h / (std::cbrt(6 * std::sqrt(2.0) * v) * std::sqrt(2.0 / 3.0));
}
double height_for_ratio(double ratio) {
  double lo = 1e-6, hi = 1e6;  // base_ratio increases with h
  for (int i = 0; i < 200; ++i) {
    const double mid = std::sqrt(lo * hi);
    (base_ratio(mid) < ratio ? lo : hi) = mid;
  }
  return lo;
}

CellStatus single_tet_status(const std::array<Vec3, 4>& x) {
  Grains g;
  for (const Vec3& p : x) g.add(p, 0.01);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  EXPECT_EQ(cells.cells().size(), 1u);
  return cells.cells().status.at(0);
}

TEST(LiquidCells3D, HeightRatioBoundsRemoveFlatAndNeedleTetrahedra) {
  // Flat: the smallest height is the apex's; needle: the largest is.
  EXPECT_EQ(single_tet_status(pyramid(height_for_ratio(0.09))), CellStatus::kExterior);
  EXPECT_EQ(single_tet_status(pyramid(height_for_ratio(0.11))), CellStatus::kFreeSurface);
  EXPECT_EQ(single_tet_status(pyramid(height_for_ratio(9.5))), CellStatus::kFreeSurface);
  EXPECT_EQ(single_tet_status(pyramid(height_for_ratio(10.5))), CellStatus::kExterior);
  const auto ratio = tetrahedron_height_ratios(pyramid(height_for_ratio(0.09)));
  EXPECT_NEAR(*std::min_element(ratio.begin(), ratio.end()), 0.09, 1e-9);
}

TEST(LiquidCells3D, SliverUnderAnApexIsRemovedAndItsNeighboursAreFreeSurface) {
  // Four points nearly on a circle in the plane z = 0 (a sliver: all heights tiny) and an apex
  // far above: the sliver and the two tetrahedra on its upper facets.
  const double eps = 0.005;  // height ratio about 0.064
  Grains g;
  g.add({1, 0, eps}, 0.05);
  g.add({0, 1, -eps}, 0.05);
  g.add({-1, 0, eps}, 0.05);
  g.add({0, -1, -eps}, 0.05);
  g.add({0, 0, 3}, 0.05);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  const auto& m = cells.cells();
  ASSERT_EQ(m.size(), 3u);
  int slivers = 0;
  for (std::size_t c = 0; c < m.size(); ++c) {
    auto v = m.vertices[c];
    std::sort(v.begin(), v.end());
    if (v == std::array<int, 4>{0, 1, 2, 3}) {
      ++slivers;
      EXPECT_TRUE(m.shape[c].degenerate);
      EXPECT_EQ(m.status[c], CellStatus::kExterior);
      EXPECT_EQ(m.pressure[c], 0.0);
    } else {
      EXPECT_FALSE(m.shape[c].degenerate);
      EXPECT_EQ(m.status[c], CellStatus::kFreeSurface);
    }
  }
  EXPECT_EQ(slivers, 1);
  EXPECT_EQ(cells.liquid_cells(), 2u);
  // The frame export: all cells, or the active ones only.
  EXPECT_EQ(cells.frame().vertices.size(), 12u);
  const LiquidFrame3D active = cells.frame(true);
  EXPECT_EQ(active.pressure.size(), 2u);
  for (auto s : active.status) EXPECT_EQ(s, std::uint32_t(CellStatus::kFreeSurface));
}

TEST(LiquidCells3D, DihedralBoundIsOffByDefaultAndRemovesWhenSet) {
  // A tetrahedron with height ratios within [0.1, 10] but a dihedral angle near 160°.
  const std::array<Vec3, 4> x{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0.5, 1, 0.0},
                              Vec3{0.5, 0.35, 0.08}};
  const auto ratio = tetrahedron_height_ratios(x);
  ASSERT_GT(*std::min_element(ratio.begin(), ratio.end()), 0.1);
  const auto a = tetrahedron_dihedral_angles(x);
  const double largest = *std::max_element(a.begin(), a.end()) * 180 / kPi;
  ASSERT_GT(largest, 150.0);
  // Dihedral angles of a regular tetrahedron: arccos(1/3).
  for (double t : tetrahedron_dihedral_angles(
           {Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}}))
    EXPECT_NEAR(t, std::acos(1.0 / 3.0), 1e-12);
  Grains g;
  for (const Vec3& p : x) g.add(p, 0.01);
  LiquidCells3D off(quiet());
  off.update(g.x, g.r, g.v, 1e-3);
  EXPECT_EQ(off.cells().status[0], CellStatus::kFreeSurface);
  LiquidCells3DOptions o;
  o.max_dihedral_deg = 150.0;
  LiquidCells3D on(quiet(), o);
  on.update(g.x, g.r, g.v, 1e-3);
  EXPECT_EQ(on.cells().status[0], CellStatus::kExterior);
}

TEST(LiquidCells3D, SingleMovingSphereGivesTheStokesFieldAtTheCentroidsOfItsCells) {
  const int m = 6;
  const double d = 2e-4, r = 0.6e-4;
  Grains g = bcc_block(m, d, r);
  const int moving = bcc_centre(m, 2, 3, 2);
  const Vec3 vel{3e-3, 1e-3, -2e-3};
  g.v[moving] = vel;
  LiquidParameters p = quiet();
  p.exchange_sweeps = 0;  // the first step before exchange
  LiquidCells3D cells(p);
  cells.update(g.x, g.r, g.v, 1e-6);
  const auto& mesh = cells.cells();
  int around = 0, ahead = 0;
  const std::vector<double> first = mesh.pressure;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.vertices[c];
    if (std::find(v.begin(), v.end(), moving) == v.end()) {
      EXPECT_EQ(mesh.pressure[c], 0.0);
      continue;
    }
    ASSERT_EQ(mesh.status[c], CellStatus::kInterior);
    ++around;
    // [6.1] written as Stokes' field: p = (3/2) η r (v · (x − c)) / R³, positive ahead.
    const Vec3 to = mesh.shape[c].centroid - g.x[moving];
    const double big_r = norm(to);
    const double expected = 1.5 * p.viscosity * r * dot(vel, to) / (big_r * big_r * big_r);
    EXPECT_NEAR(mesh.pressure[c], expected,
                1e-12 * 1.5 * p.viscosity * r * norm(vel) / (big_r * big_r));
    ahead += expected > 0.0;
  }
  EXPECT_EQ(around, 24);
  EXPECT_GT(ahead, 0);
  EXPECT_LT(ahead, 24);
  // The next step adds the field to last step's pressure [6.1].
  cells.update(g.x, g.r, g.v, 1e-6);
  for (std::size_t c = 0; c < mesh.size(); ++c)
    EXPECT_NEAR(mesh.pressure[c], 2 * first[c], 1e-12 + 1e-12 * std::abs(first[c]));
  // The field is high ahead and low behind: the grain is pushed back; drag [6.5] with 4π, the
  // shear part (the field's F_p is the pressure part).
  EXPECT_LT(dot(cells.loads().pressure_force[moving], vel), 0.0);
  const Vec3 drag = cells.loads().drag_force[moving];
  EXPECT_NEAR(norm(drag + vel * (4 * kPi * p.viscosity * r)), 0.0, 1e-12 * norm(drag));
  EXPECT_EQ(norm(cells.loads().drag_force[0]), 0.0);
}

TEST(LiquidCells3D, DragCoefficientIsTheCaseKeyAndTheViscousMomentIsEightPi) {
  LiquidParameters p = quiet();
  p.drag_coefficient_3d = 4.0;  // the scan's reading
  Grains g = bcc_block(2, 1e-3, 0.3e-3);
  g.v[3] = {1e-3, 0, 0};
  LiquidCells3D cells(p);
  cells.update(g.x, g.r, g.v, 1e-6);
  EXPECT_NEAR(cells.loads().drag_force[3].x, -4 * kPi * p.viscosity * 0.3e-3 * 1e-3, 1e-18);
  std::vector<Vec3> moments;
  const std::vector<Vec3> omega(g.r.size(), Vec3{0, 0, 2.0});
  viscous_moments_3d(p, g.r, omega, moments);
  ASSERT_EQ(moments.size(), g.r.size());
  EXPECT_NEAR(moments[0].z, -8 * kPi * p.viscosity * std::pow(0.3e-3, 3) * 2.0, 1e-20);
  EXPECT_THROW(viscous_moments_3d(p, g.r, std::vector<Vec3>(2), moments), std::invalid_argument);
}

TEST(LiquidCells3D, ExchangeOnTheTetrahedraKeepsAUniformPressureUniformAndMakesNoNewExtrema) {
  Grains g = jittered_lattice(6, 1.0, 0.3, 0.2, 5);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  const auto& m = cells.cells();
  const std::size_t n = m.size();
  std::vector<std::array<double, 4>> open(n);
  std::vector<double> size(n);
  std::vector<char> held(n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t open_facets = 0;
  for (std::size_t c = 0; c < n; ++c) {
    open[c] = m.shape[c].open;
    size[c] = m.shape[c].size;
    held[c] = m.status[c] != CellStatus::kInterior;
    for (double l : open[c]) open_facets += l > 0.0;
  }
  ASSERT_GT(open_facets, n);  // the gaps are open at r = 0.3
  std::vector<double> pr(n, 7.5e4), scratch;
  exchange_pressure<4>(m.neighbours, open, size, held, pr, 10, scratch);
  for (double x : pr) EXPECT_NEAR(x, 7.5e4, 1e-9);
  std::vector<double> before(n);
  for (auto& x : before) x = 1e5 * u(rng);
  pr = before;
  exchange_pressure<4>(m.neighbours, open, size, held, pr, 1, scratch);
  std::size_t changed = 0;
  for (std::size_t c = 0; c < n; ++c) {
    double lo = before[c], hi = before[c];
    for (int k : m.neighbours[c])
      if (k >= 0) {
        lo = std::min(lo, before[k]);
        hi = std::max(hi, before[k]);
      }
    EXPECT_GE(pr[c], lo - 1e-9);
    EXPECT_LE(pr[c], hi + 1e-9);
    if (held[c]) {
      EXPECT_EQ(pr[c], before[c]);
    }
    changed += pr[c] != before[c];
  }
  EXPECT_GT(changed, n / 4);
}

TEST(LiquidCells3D, ExchangeSpreadsThePressureAndFreeSurfaceHoldsAtmospheric) {
  const int m = 5;
  Grains g = bcc_block(m, 2e-4, 0.6e-4);
  const int moving = bcc_centre(m, 2, 2, 2);
  g.v[moving] = {5e-3, 0, 0};
  LiquidParameters p = quiet();
  p.atmospheric_pressure = 1e5;
  LiquidCells3D cells(p);
  for (int i = 0; i < 5; ++i) cells.update(g.x, g.r, g.v, 1e-6);
  const auto& mesh = cells.cells();
  int changed = 0;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (mesh.status[c] == CellStatus::kFreeSurface) {
      EXPECT_EQ(mesh.pressure[c], 1e5);
    }
    const auto& v = mesh.vertices[c];
    if (mesh.status[c] == CellStatus::kInterior && mesh.pressure[c] != 1e5 &&
        std::find(v.begin(), v.end(), moving) == v.end())
      ++changed;
  }
  EXPECT_GT(changed, 24);  // the exchange carried pressure beyond the first ring
}

TEST(LiquidCells3D, UniformPressureOnTheShellAroundAnInteriorSphereGivesZeroNetForce) {
  // Geometry: Σ unit forces over the closed shell of cells around any interior grain is zero
  // (the cones' flat sectors cancel pairwise), on a random mesh.
  Grains g = jittered_lattice(6, 1.0, 0.3, 0.25, 9);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-3);
  const auto& m = cells.cells();
  std::vector<Vec3> sum(g.x.size());
  std::vector<double> magnitude(g.x.size(), 0.0);
  std::vector<char> on_hull(g.x.size(), 0);
  for (std::size_t c = 0; c < m.size(); ++c)
    for (int j = 0; j < 4; ++j) {
      const int v = m.vertices[c][j];
      sum[v] += m.shape[c].unit_force[j];
      magnitude[v] += norm(m.shape[c].unit_force[j]);
      for (int k = 0; k < 4; ++k)
        if (m.neighbours[c][k] < 0 && k != j) on_hull[v] = 1;
    }
  int interior = 0;
  for (std::size_t v = 0; v < g.x.size(); ++v) {
    if (on_hull[v]) continue;
    ++interior;
    EXPECT_GT(magnitude[v], 0.1);
    EXPECT_LT(norm(sum[v]), 1e-12 * magnitude[v]) << "grain " << v;
  }
  EXPECT_GT(interior, 20);
  // Through the model: volume constancy with a uniform compression gives every interior cell
  // the same pressure; the centre grain of a BCC block (all its cells interior) feels none.
  const int mb = 4;
  Grains b = bcc_block(mb, 1.0, 0.3);
  LiquidParameters p = quiet();
  p.model = PressureModel::kVolumeConstancy;
  p.bulk_modulus = 1e6;
  p.exchange_sweeps = 0;
  LiquidCells3D vc(p);
  vc.update(b.x, b.r, b.v, 1e-3);
  for (auto& x : b.x) x *= 0.99;
  vc.update(b.x, b.r, b.v, 1e-3);
  const int centre = bcc_centre(mb, 1, 1, 1);
  double total = 0.0;
  const auto& mm = vc.cells();
  for (std::size_t c = 0; c < mm.size(); ++c)
    for (int j = 0; j < 4; ++j)
      if (mm.vertices[c][j] == centre) {
        ASSERT_EQ(mm.status[c], CellStatus::kInterior);
        EXPECT_GT(mm.pressure[c], 0.0);
        total += norm(mm.shape[c].unit_force[j]) * mm.pressure[c];
      }
  EXPECT_GT(total, 1e3);
  EXPECT_LT(norm(vc.loads().pressure_force[centre]), 1e-9 * total);
}

// Solid angle at vertex 0 by Girard's theorem (spherical excess of the trihedral angle: the
// three dihedral angles at the edges from vertex 0 minus π), independent of the
// Van Oosterom–Strackee formula the code uses.
double girard(Vec3 o, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 e[3] = {a - o, b - o, c - o};
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = e[i], v = e[(i + 1) % 3], w = e[(i + 2) % 3];
    // Dihedral at edge u between the planes (u, v) and (u, w).
    const Vec3 n1 = cross(u, v), n2 = cross(u, w);
    sum += std::acos(std::clamp(dot(n1, n2) / (norm(n1) * norm(n2)), -1.0, 1.0));
  }
  return sum - kPi;
}

TEST(LiquidCells3D, SectorVolumesFollowTheExactSolidAngles) {
  const std::array<Vec3, 4> corner{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  const std::array<Vec3, 4> regular{Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1},
                                    Vec3{-1, -1, 1}};
  const std::array<Vec3, 4> skew{Vec3{0.1, -0.2, 0}, Vec3{1.3, 0.1, 0.2}, Vec3{0.4, 1.1, -0.1},
                                 Vec3{0.2, 0.3, 0.9}};
  for (const auto& x : {corner, regular, skew}) {
    const auto omega = tetrahedron_solid_angles(x);
    double total = 0.0;
    for (int j = 0; j < 4; ++j) {
      const double exact = girard(x[j], x[(j + 1) % 4], x[(j + 2) % 4], x[(j + 3) % 4]);
      EXPECT_NEAR(omega[j], exact, 1e-12);
      total += exact;
    }
    const std::array<double, 4> r{0.05, 0.08, 0.03, 0.1};
    const auto s = tetrahedron_cell(x, r, 0.1, 10.0);
    double sectors = 0.0;
    for (int j = 0; j < 4; ++j)
      sectors +=
          girard(x[j], x[(j + 1) % 4], x[(j + 2) % 4], x[(j + 3) % 4]) * r[j] * r[j] * r[j] / 3.0;
    const double volume = std::abs(det3(x[1] - x[0], x[2] - x[0], x[3] - x[0])) / 6.0;
    EXPECT_NEAR(s.size, volume, 1e-14);
    EXPECT_NEAR(s.liquid, volume - sectors, 1e-14);
    EXPECT_GT(total, 0.0);
  }
  EXPECT_NEAR(tetrahedron_solid_angles(corner)[0], kPi / 2, 1e-14);  // an octant
  EXPECT_NEAR(tetrahedron_solid_angles(regular)[0], std::acos(23.0 / 27.0), 1e-12);
}

TEST(LiquidCells3D, GlobalBulkTermSucksTheOuterGrainsInAndCavitationBoundsIt) {
  const int m = 3;
  const double d = 2e-4;
  Grains g = bcc_block(m, d, 0.6e-4);
  LiquidParameters p = quiet();
  p.model = PressureModel::kVolumeConstancy;
  p.bulk_modulus = 1.0;  // the per-cell term: negligible here
  p.global_bulk_modulus = 1e9;
  LiquidCells3D a(p);
  a.update(g.x, g.r, g.v, 1e-6);
  const double l0 = a.totals().liquid_volume;
  EXPECT_EQ(a.totals().liquid_volume0, l0);
  EXPECT_EQ(a.totals().global_pressure, 0.0);
  const Vec3 centre = Vec3{1, 1, 1} * (0.5 * m * d);
  for (auto& x : g.x) x = centre + (x - centre) * 1.01;
  a.update(g.x, g.r, g.v, 1e-6);
  const auto& t = a.totals();
  ASSERT_GT(t.liquid_volume, l0);
  const double pg = -p.global_bulk_modulus * (t.liquid_volume - l0) / l0;
  EXPECT_NEAR(t.global_pressure, pg, 1e-12 * std::abs(pg));
  const auto& mesh = a.cells();
  double worst = 0.0;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (!is_active(mesh.status[c])) continue;
    // The per-cell term adds at most K × strain = 1 Pa × O(1).
    worst = std::max(worst, std::abs(mesh.pressure[c] - pg));
  }
  EXPECT_LT(worst, 10.0);
  const auto& f = a.loads().pressure_force;
  const double scale = std::abs(pg) * d * d;
  for (int k = 0; k < m; ++k)  // the cube centres are surrounded by cells: the forces cancel
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) EXPECT_LT(norm(f[bcc_centre(m, i, j, k)]), 1e-9 * scale);
  int pulled = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i)
    if (dot(f[i], g.x[i] - centre) / norm(g.x[i] - centre) < -0.05 * scale) ++pulled;
  EXPECT_EQ(pulled, (m + 1) * (m + 1) * (m + 1) - (m - 1) * (m - 1) * (m - 1));  // the outside
  // Cavitation at half the suction: every active cell at −p_cav, none below.
  p.cavitation_pressure = 0.5 * std::abs(pg);
  LiquidCells3D b(p);
  for (auto& x : g.x) x = centre + (x - centre) / 1.01;
  b.update(g.x, g.r, g.v, 1e-6);
  for (auto& x : g.x) x = centre + (x - centre) * 1.01;
  b.update(g.x, g.r, g.v, 1e-6);
  EXPECT_EQ(b.totals().cavitated, b.totals().active());
  for (std::size_t c = 0; c < b.cells().size(); ++c)
    if (is_active(b.cells().status[c])) {
      EXPECT_NEAR(b.cells().pressure[c], -p.cavitation_pressure, 1e-9 * p.cavitation_pressure);
    }
}

TEST(LiquidCells3D, PressureIsCarriedOverUnchangedCellsAndAcrossARebuild) {
  const int m = 4;
  Grains g = bcc_block(m, 2e-4, 0.6e-4);
  g.v[bcc_centre(m, 2, 2, 2)] = {4e-3, 0, 1e-3};
  LiquidParameters p = quiet();
  LiquidCells3D a(p);
  LiquidParameters pr = p;
  pr.rebuild_every_step = true;
  LiquidCells3D b(pr);
  for (int i = 0; i < 3; ++i) {
    a.update(g.x, g.r, g.v, 1e-6);
    b.update(g.x, g.r, g.v, 1e-6);
  }
  ASSERT_EQ(keys(a.cells()), keys(b.cells()));
  double sa = 0, sb = 0;
  for (double x : a.cells().pressure) sa += std::abs(x);
  for (double x : b.cells().pressure) sb += std::abs(x);
  EXPECT_GT(sa, 0.0);
  EXPECT_NEAR(sa, sb, 1e-12 * sa);
}

TEST(LiquidCells3D, VolumeConstancyPushesACompressedCellBack) {
  const int m = 3;
  Grains g = bcc_block(m, 1.0, 0.3);
  LiquidParameters p = quiet();
  p.model = PressureModel::kVolumeConstancy;
  p.bulk_modulus = 2e5;
  LiquidCells3D cells(p);
  cells.update(g.x, g.r, g.v, 1e-3);
  for (double pr : cells.cells().pressure) EXPECT_EQ(pr, 0.0);
  const int squeezed = bcc_centre(m, 1, 1, 1);
  g.x[squeezed].z -= 0.03;  // into the cells below it
  cells.update(g.x, g.r, g.v, 1e-3);
  const auto& mesh = cells.cells();
  double below = 0.0;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    const auto& v = mesh.vertices[c];
    if (std::find(v.begin(), v.end(), squeezed) == v.end()) continue;
    if (mesh.shape[c].centroid.z < g.x[squeezed].z - 0.1) {
      EXPECT_LT(mesh.volume_strain[c], 0.0);
      below = std::max(below, mesh.pressure[c]);
    }
  }
  EXPECT_GT(below, 0.0);
  EXPECT_GT(cells.loads().pressure_force[squeezed].z, 0.0);  // pushed back up
  LiquidCells3D thesis(quiet());                             // the thesis's model does not respond
  g.x[squeezed].z += 0.03;
  thesis.update(g.x, g.r, g.v, 1e-3);
  g.x[squeezed].z -= 0.03;
  thesis.update(g.x, g.r, g.v, 1e-3);
  for (double pr : thesis.cells().pressure) EXPECT_EQ(pr, 0.0);
}

TEST(LiquidCells3D, BadInputIsRefusedWithAMessage) {
  LiquidCells3D cells(quiet());
  Grains g = cubic_lattice(3, 1.0, 0.3);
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
  Grains flat;
  for (int i = 0; i < 5; ++i) flat.add({double(i), double(i * i % 3), 0}, 0.3);
  cells.reset();
  EXPECT_THROW(cells.update(flat.x, flat.r, flat.v, 1e-3), std::invalid_argument);
  // The flat-array form gives the same cells and checks its sizes.
  Grains k = jittered_lattice(3, 1.0, 0.3, 0.1, 4);
  std::vector<double> xyz, vxyz;
  for (const Vec3& x : k.x) xyz.insert(xyz.end(), {x.x, x.y, x.z});
  vxyz.assign(xyz.size(), 0.0);
  LiquidCells3D flat_form(quiet()), vec_form(quiet());
  flat_form.update_xyz(xyz, k.r, vxyz, 1e-3);
  vec_form.update(k.x, k.r, k.v, 1e-3);
  EXPECT_EQ(keys(flat_form.cells()), keys(vec_form.cells()));
  xyz.pop_back();
  EXPECT_THROW(flat_form.update_xyz(xyz, k.r, vxyz, 1e-3), std::invalid_argument);
  LiquidCells3DOptions o;
  o.rebuild_fraction = 2;
  EXPECT_THROW(LiquidCells3D(quiet(), o), std::invalid_argument);
  // A moved grain landing on another one's centre is refused too.
  LiquidCells3D moving(quiet());
  Grains j = jittered_lattice(4, 1.0, 0.3, 0.1, 2);
  moving.update(j.x, j.r, j.v, 1e-3);
  j.x[5] = j.x[6];
  EXPECT_THROW(moving.update(j.x, j.r, j.v, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::dem::liquid
