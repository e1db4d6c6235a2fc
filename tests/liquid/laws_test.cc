// Cell geometry, the flow laws and the exchange rule on constructed cells (no triangulation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "dem_service/liquid/cells/cell_geometry.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/liquid/cells/liquid_parameters.h"
#include "dem_service/liquid/cells/pressure_exchange.h"

namespace mushy::dem::liquid {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(CellGeometry, TriangleAnglesSumToPiAndAngleBoundsAreTheStatedOnes) {
  const auto a = triangle_angles({0, 0}, {3, 0}, {1, 2});
  EXPECT_NEAR(a[0] + a[1] + a[2], kPi, 1e-14);
  // Isosceles triangles whose base angles are just above / below 10°.
  auto iso = [](double base_deg) {
    const double t = std::tan(base_deg * kPi / 180.0);
    return std::array<Vec2, 3>{Vec2{0, 0}, Vec2{2, 0}, Vec2{1, t}};
  };
  const std::array<double, 3> r{0.1, 0.1, 0.1};
  EXPECT_FALSE(triangle_cell(iso(10.2), r, 10, 170, 1).degenerate);  // apex 159.6°
  EXPECT_TRUE(triangle_cell(iso(9.8), r, 10, 170, 1).degenerate);    // base < 10°
  // A wide triangle: apex > 170° while the base angles are checked too.
  EXPECT_TRUE(triangle_cell(iso(4.0), r, 0.0, 170, 1).degenerate);   // apex 172°
  EXPECT_FALSE(triangle_cell(iso(6.0), r, 0.0, 170, 1).degenerate);  // apex 168°
}

TEST(CellGeometry, TriangleLiquidAreaIsTheCellMinusTheSectors) {
  // Equilateral triangle of side 2 with unit discs touching: liquid = √3 − π/2.
  const auto s =
      triangle_cell({Vec2{0, 0}, Vec2{2, 0}, Vec2{1, std::sqrt(3.0)}}, {1, 1, 1}, 10, 170, 1);
  EXPECT_NEAR(s.size, std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(s.liquid, std::sqrt(3.0) - kPi / 2, 1e-14);
  for (double l : s.open) EXPECT_NEAR(l, 0.0, 1e-14);
  EXPECT_NEAR(s.circumradius, 2.0 / std::sqrt(3.0), 1e-14);
  const auto g = triangle_cell({Vec2{0, 0}, Vec2{3, 0}, Vec2{0, 4}}, {0.5, 1.0, 0.25}, 10, 170, 1);
  EXPECT_NEAR(g.open[0], 5.0 - 1.0 - 0.25, 1e-14);  // edge 1–2
  EXPECT_NEAR(g.open[1], 4.0 - 0.25 - 0.5, 1e-14);  // edge 2–0
  EXPECT_NEAR(g.open[2], 3.0 - 0.5 - 1.0, 1e-14);   // edge 0–1
}

TEST(CellGeometry, ArcForceIsTheIntegralOfUniformPressureOverTheArc) {
  const Vec2 c{0.3, -0.2}, a{1.5, 0.4}, b{-0.2, 1.1};
  const double r = 0.4, p = 2.5;
  const Vec2 f = arc_pressure_force_2d(p, c, r, a, b);
  // −∫ P n r dφ over the arc between the directions of a and b, by the midpoint rule.
  const double t0 = std::atan2((a - c).y, (a - c).x), t1 = std::atan2((b - c).y, (b - c).x);
  const int n = 20000;
  Vec2 sum{};
  for (int i = 0; i < n; ++i) {
    const double t = t0 + (t1 - t0) * (i + 0.5) / n;
    sum -= Vec2{std::cos(t), std::sin(t)} * (p * r * (t1 - t0) / n);
  }
  EXPECT_NEAR(f.x, sum.x, 1e-8);
  EXPECT_NEAR(f.y, sum.y, 1e-8);
}

TEST(CellGeometry, UniformPressureOnAClosedRingOfTrianglesGivesZeroNetForce2D) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  const Vec2 c{0.1, 0.2};
  for (int ring : {3, 5, 7, 12}) {
    std::vector<Vec2> pts;
    for (int k = 0; k < ring; ++k) {
      const double t = 2 * kPi * (k + jitter(rng)) / ring;
      pts.push_back(c + Vec2{std::cos(t), std::sin(t)} * (1.0 + jitter(rng)));
    }
    Vec2 total{};
    double magnitude = 0.0;
    for (int k = 0; k < ring; ++k) {
      const Vec2 f = arc_pressure_force_2d(3.0, c, 0.45, pts[k], pts[(k + 1) % ring]);
      total += f;
      magnitude += norm(f);
    }
    EXPECT_GT(magnitude, 1.0);
    EXPECT_NEAR(total.x, 0.0, 1e-12 * magnitude) << ring;
    EXPECT_NEAR(total.y, 0.0, 1e-12 * magnitude) << ring;
  }
}

TEST(CellGeometry, TetrahedronSolidAnglesHeightRatiosAndLiquidVolume) {
  // Regular tetrahedron of edge 2√2: solid angle acos(23/27) at each vertex; ratios 1.
  const std::array<Vec3, 4> x{Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}};
  const double edge = 2 * std::sqrt(2.0);
  const auto om = tetrahedron_solid_angles(x);
  for (double o : om) EXPECT_NEAR(o, std::acos(23.0 / 27.0), 1e-12);
  for (double h : tetrahedron_height_ratios(x)) EXPECT_NEAR(h, 1.0, 1e-12);
  const double r = 0.5 * edge;  // touching spheres
  const auto s = tetrahedron_cell(x, {r, r, r, r}, 0.1, 10);
  const double volume = edge * edge * edge / (6 * std::sqrt(2.0));
  EXPECT_NEAR(s.size, volume, 1e-12);
  EXPECT_NEAR(s.liquid, volume - 4 * om[0] * r * r * r / 3, 1e-12);
  EXPECT_NEAR(s.circumradius, std::sqrt(3.0), 1e-12);
  // Touching spheres leave the curved triangle between three great circles open.
  for (double l : s.open) EXPECT_NEAR(l, (std::sqrt(3.0) / 4 - kPi / 8) * edge * edge, 1e-12);
  EXPECT_FALSE(s.degenerate);
  // Right-corner tetrahedron: solid angle π/2 at the corner.
  const std::array<Vec3, 4> corner{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};
  EXPECT_NEAR(tetrahedron_solid_angles(corner)[0], kPi / 2, 1e-12);
}

TEST(CellGeometry, SliverAndNeedleTetrahedraAreDegenerateByTheHeightRatio) {
  const std::array<double, 4> r{0.05, 0.05, 0.05, 0.05};
  // Sliver: a square's four corners lifted alternately by ±h: flat, every height small.
  auto sliver = [](double h) {
    return std::array<Vec3, 4>{Vec3{1, 0, h}, Vec3{-1, 0, h}, Vec3{0, 1, -h}, Vec3{0, -1, -h}};
  };
  const auto thin = tetrahedron_height_ratios(sliver(0.001));
  EXPECT_LT(*std::min_element(thin.begin(), thin.end()), 0.1);
  EXPECT_TRUE(tetrahedron_cell(sliver(0.001), r, 0.1, 10).degenerate);
  EXPECT_FALSE(tetrahedron_cell(sliver(0.7), r, 0.1, 10).degenerate);
  // Needle: a tiny base and a far apex: the height over the base is > 10 regular heights.
  const std::array<Vec3, 4> needle{Vec3{0, 0, 0}, Vec3{0.01, 0, 0}, Vec3{0, 0.01, 0},
                                   Vec3{0, 0, 50}};
  const auto hr = tetrahedron_height_ratios(needle);
  EXPECT_GT(hr[3], 10.0);
  EXPECT_TRUE(tetrahedron_cell(needle, r, 0.0, 10).degenerate);  // by the upper bound alone
}

// −∫ n dS over the sphere's part inside the cone at c spanned by a, b, d, by quadrature on a
// Fibonacci lattice of directions.
Vec3 cone_force_by_quadrature(Vec3 c, double r, Vec3 a, Vec3 b, Vec3 d, int samples) {
  const Vec3 u = a - c, v = b - c, w = d - c;
  const double det = dot(u, cross(v, w));
  Vec3 sum{};
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / samples, s = std::sqrt(1 - z * z);
    const Vec3 n{s * std::cos(golden * i), s * std::sin(golden * i), z};
    // n = α u + β v + γ w with all coefficients positive: inside the cone.
    const double al = dot(n, cross(v, w)) / det, be = dot(u, cross(n, w)) / det,
                 ga = dot(u, cross(v, n)) / det;
    if (al > 0 && be > 0 && ga > 0) sum -= n * (4 * kPi * r * r / samples);
  }
  return sum;
}

TEST(CellGeometry, ConeForceIsTheIntegralOfUniformPressureOverTheSphericalPatch) {
  const Vec3 c{0.1, 0.0, -0.2}, a{1.2, 0.3, 0.1}, b{0.0, 1.1, 0.4}, d{0.3, 0.2, 1.3};
  const Vec3 f = cone_pressure_force_3d(1.0, c, 0.5, a, b, d);
  const Vec3 q = cone_force_by_quadrature(c, 0.5, a, b, d, 400000);
  EXPECT_NEAR(f.x, q.x, 2e-3 * norm(f));
  EXPECT_NEAR(f.y, q.y, 2e-3 * norm(f));
  EXPECT_NEAR(f.z, q.z, 2e-3 * norm(f));
}

TEST(CellGeometry, UniformPressureOnAClosedRingOfTetrahedraGivesZeroNetForce3D) {
  // The star of a vertex: the centre joined to the 8 faces of a perturbed octahedron and the 20
  // faces of a perturbed icosahedron.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  const Vec3 c{0.2, -0.1, 0.3};
  auto check = [&](std::vector<Vec3> v, const std::vector<std::array<int, 3>>& faces) {
    for (auto& p : v) p = c + p + Vec3{jitter(rng), jitter(rng), jitter(rng)};
    Vec3 total{};
    double magnitude = 0.0;
    for (const auto& f : faces) {
      const Vec3 force = cone_pressure_force_3d(2.0, c, 0.4, v[f[0]], v[f[1]], v[f[2]]);
      total += force;
      magnitude += norm(force);
    }
    EXPECT_GT(magnitude, 0.5);
    EXPECT_NEAR(norm(total), 0.0, 1e-12 * magnitude);
  };
  check({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
        {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}});
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> ico{{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                        {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : ico) p = p / std::sqrt(1 + t * t);
  check(ico, {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
              {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
              {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}});
}

TEST(CellGeometry, OpenFaceAreaIsTheTriangleMinusGreatCircleSectors) {
  // Right triangle with legs 3, 4; spheres 0.5 at each vertex: area 6 − ½·0.25·π.
  EXPECT_NEAR(open_face_area({0, 0, 0}, {3, 0, 0}, {0, 4, 0}, 0.5, 0.5, 0.5),
              6.0 - 0.5 * 0.25 * kPi, 1e-12);
}

TEST(FlowLaws, OseenAndStokesFieldsAndDrag) {
  LiquidParameters p;
  p.viscosity = 8e-3;
  p.density = 6900;
  const double r = 1e-4, speed = 1e-3;  // Re = 0.086
  const double den = std::log(4 * p.viscosity / (p.density * r * speed)) - kEulerGamma + 0.5;
  // [5.1] ahead (Θ = 0) at R = 3r, and at Θ = 60°.
  EXPECT_NEAR(oseen_pressure_2d(p, {3 * r, 0}, {0, 0}, r, {speed, 0}, nullptr),
              2 * p.viscosity * speed / den / (3 * r), 1e-9);
  EXPECT_NEAR(
      oseen_pressure_2d(p, {0.5 * 2 * r, std::sqrt(3.0) * r}, {0, 0}, r, {speed, 0}, nullptr),
      2 * p.viscosity * speed / den * 0.5 / (2 * r), 1e-9);
  // [6.1]: positive ahead, (3/2) η r v / R².
  EXPECT_NEAR(stokes_pressure_3d(p, {0, 0, 2 * r}, {0, 0, 0}, r, {0, 0, speed}),
              1.5 * p.viscosity * r * speed / (4 * r * r), 1e-9);
  EXPECT_LT(stokes_pressure_3d(p, {0, 0, -2 * r}, {0, 0, 0}, r, {0, 0, speed}), 0.0);
  // [5.5], [5.6], [6.5] (4π, the shear part, by default: F_p [6.7] is the pressure part; 6π
  // when asked), [6.6].
  const Vec2 f = drag_force_2d(p, r, {speed, 0}, nullptr);
  EXPECT_NEAR(f.x, -2 * kPi * p.viscosity * speed / den, 1e-15);
  EXPECT_NEAR(viscous_moment_2d(p, r, 3.0), -4 * kPi * p.viscosity * 3.0 * r * r, 1e-20);
  EXPECT_NEAR(drag_force_3d(p, r, {0, speed, 0}).y, -4 * kPi * p.viscosity * r * speed, 1e-18);
  p.drag_coefficient_3d = 6.0;
  EXPECT_NEAR(drag_force_3d(p, r, {0, speed, 0}).y, -6 * kPi * p.viscosity * r * speed, 1e-18);
  EXPECT_NEAR(viscous_moment_3d(p, r, {0, 0, 2.0}).z, -8 * kPi * p.viscosity * r * r * r * 2.0,
              1e-22);
  // Past the Reynolds limit the logarithm is frozen and the hit counted.
  std::uint64_t hits = 0;
  const Vec2 fast = drag_force_2d(p, r, {10.0, 0}, &hits);
  EXPECT_EQ(hits, 1u);
  EXPECT_LT(fast.x, 0.0);
}

TEST(LiquidParametersTest, RefusesValuesOutsideTheirRangeNamingThem) {
  LiquidParameters p;
  EXPECT_NO_THROW(p.validate());
  p.model = PressureModel::kVolumeConstancy;
  try {
    p.validate();
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bulk_modulus"), std::string::npos);
  }
  p = LiquidParameters{};
  p.min_angle_deg = 70;
  EXPECT_THROW(p.validate(), std::invalid_argument);
  p = LiquidParameters{};
  p.reynolds_limit = 4;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

// --- the exchange rule on constructed meshes (triangles: N = 3) ---

struct Graph {
  std::vector<std::array<int, 3>> nb;
  std::vector<std::array<double, 3>> open;
  std::vector<double> size;
  std::vector<char> held;
};

// A random symmetric cell graph: each cell has up to 3 neighbours, L symmetric.
Graph random_graph(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  Graph g;
  g.nb.assign(n, {-1, -1, -1});
  g.open.assign(n, {0, 0, 0});
  g.size.resize(n);
  g.held.assign(n, 0);
  for (int i = 0; i < n; ++i) g.size[i] = u(rng);
  for (int i = 0; i + 1 < n; ++i) {  // a chain plus random chords
    g.nb[i][0] = i + 1;
    g.nb[i + 1][1] = i;
    g.open[i][0] = g.open[i + 1][1] = u(rng);
  }
  for (int i = 0; i + 5 < n; i += 3) {
    g.nb[i][2] = i + 5;
    g.nb[i + 5][2] = i;
    g.open[i][2] = g.open[i + 5][2] = u(rng);
  }
  return g;
}

TEST(PressureExchange, UniformPressureStaysUniformAndNoNewExtremaAppear) {
  Graph g = random_graph(40, 1);
  std::vector<double> p(40, 7.5), scratch;
  exchange_pressure<3>(g.nb, g.open, g.size, g.held, p, 3, scratch);
  for (double x : p) EXPECT_NEAR(x, 7.5, 1e-12);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-3, 5);
  for (double& x : p) x = u(rng);
  const std::vector<double> before = p;
  exchange_pressure<3>(g.nb, g.open, g.size, g.held, p, 1, scratch);
  for (int m = 0; m < 40; ++m) {
    double lo = before[m], hi = before[m];
    for (int j = 0; j < 3; ++j)
      if (g.nb[m][j] >= 0) {
        lo = std::min(lo, before[g.nb[m][j]]);
        hi = std::max(hi, before[g.nb[m][j]]);
      }
    EXPECT_GE(p[m], lo - 1e-12);
    EXPECT_LE(p[m], hi + 1e-12);
  }
}

TEST(PressureExchange, TwoCellsAloneMixAtTheVolumeWeightedMeanConservingSumSP) {
  Graph g;
  g.nb = {{1, -1, -1}, {0, -1, -1}};
  g.open = {{0.3, 0, 0}, {0.3, 0, 0}};
  g.size = {1.0, 3.0};
  g.held = {0, 0};
  std::vector<double> p{4.0, 0.0}, scratch;
  exchange_pressure<3>(g.nb, g.open, g.size, g.held, p, 1, scratch);
  EXPECT_NEAR(p[0], 1.0, 1e-14);  // (1·4 + 3·0)/4 [5.3]
  EXPECT_NEAR(p[1], 1.0, 1e-14);
  EXPECT_NEAR(1.0 * p[0] + 3.0 * p[1], 4.0, 1e-14);
}

TEST(PressureExchange, SumSPConservedWhenEveryCellHasTheSameOpenWidthButNotInGeneral) {
  // A periodic ring, every cell two neighbours with the same L: Σ S P conserved, any S.
  const int n = 12;
  Graph g;
  g.nb.resize(n);
  g.open.resize(n);
  g.size.resize(n);
  g.held.assign(n, 0);
  std::vector<double> p(n), scratch;
  for (int i = 0; i < n; ++i) {
    g.nb[i] = {(i + 1) % n, (i + n - 1) % n, -1};
    g.open[i] = {0.4, 0.4, 0.0};
    g.size[i] = 1.0 + 0.3 * i;
    p[i] = std::sin(i);
  }
  auto sum_sp = [&] {
    double s = 0;
    for (int i = 0; i < n; ++i) s += g.size[i] * p[i];
    return s;
  };
  const double before = sum_sp();
  exchange_pressure<3>(g.nb, g.open, g.size, g.held, p, 5, scratch);
  EXPECT_NEAR(sum_sp(), before, 1e-12);
  // Unequal Σ L between neighbours: not conserved (documented), though still bounded.
  Graph h = random_graph(30, 9);
  std::vector<double> q(30);
  for (int i = 0; i < 30; ++i) q[i] = std::cos(i);
  double s0 = 0, s1 = 0;
  for (int i = 0; i < 30; ++i) s0 += h.size[i] * q[i];
  exchange_pressure<3>(h.nb, h.open, h.size, h.held, q, 1, scratch);
  for (int i = 0; i < 30; ++i) s1 += h.size[i] * q[i];
  EXPECT_GT(std::abs(s1 - s0), 1e-6);
}

TEST(PressureExchange, HeldCellsKeepTheirPressureAndClosedGapsIsolate) {
  Graph g;
  g.nb = {{1, -1, -1}, {0, 2, -1}, {1, -1, -1}};
  g.open = {{1.0, 0, 0}, {1.0, 0.0, 0}, {0.0, 0, 0}};  // the 1–2 gap is closed
  g.size = {1.0, 1.0, 1.0};
  g.held = {1, 0, 0};
  std::vector<double> p{0.0, 10.0, 5.0}, scratch;
  exchange_pressure<3>(g.nb, g.open, g.size, g.held, p, 1, scratch);
  EXPECT_EQ(p[0], 0.0);
  EXPECT_NEAR(p[1], 5.0, 1e-14);  // mixed with the held cell only
  EXPECT_EQ(p[2], 5.0);           // no open gap: unchanged
}

}  // namespace
}  // namespace mushy::dem::liquid
