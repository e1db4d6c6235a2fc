// The thesis's working conditions (ch. 3) as a case states them: the capsule built from the
// magnet aspect ratio xi = h/w [3.4] (geometry.magnet_aspect_ratio) and the capsule volume rate
// zeta = Vc / (V + Vc) [3.5] (fem.capsule_volume_rate) has that xi and zeta, measured on the
// deal.II solver's initial mesh (the cells' measures and the cavity's extent), not by
// re-evaluating the wall's formula; and its wall keeps elements across at the thinnest wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "fem_service/backends/dealii/capsule_solver.h"
#include "fem_service/backends/dealii/dealii_backend.h"
#include "fem_service/backends/dealii/initial_mesh.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::fem {
namespace {

const std::vector<double> kXi = {0.33, 0.5, 0.67, 1.0, 1.5, 2.0, 3.0};  // thesis ch. 3
const std::vector<double> kZeta = {0.2, 0.3, 0.4, 0.5, 0.6};            // 20 % to 60 %
constexpr double kStatedWidth = 10e-3, kStatedHeight = 10e-3;           // the case's defaults

// The volume a counter-clockwise polygon sweeps: plane strain its area x thickness, axisymmetric
// (x the radius) 2 pi int x dA, both exact for straight edges.
template <class Points>
double swept_volume(const Points& p, bool axi, double thickness) {
  double area2 = 0.0, moment6 = 0.0;  // 2 A and 6 int x dA
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec2 a = p[k], b = p[(k + 1) % p.size()];
    const double cross = a.x * b.y - b.x * a.y;
    area2 += cross;
    moment6 += (a.x + b.x) * cross;
  }
  return axi ? 2 * std::numbers::pi * moment6 / 6 : area2 / 2 * thickness;
}

struct Measured {
  double zeta = 0.0, xi = 0.0;
  double magnet_size = 0.0;     // plane strain the cavity's area, axisymmetric w^2 h
  double solver_capsule = 0.0;  // the solver's own capsule volume (deal.II quadrature)
  double meshed_capsule = 0.0;  // the same from the cells here
  int side_wall_elements = 0;   // across the side wall
  int lid_elements = 0;         // across the thinner of the lids (bottom and top)
  double wall = 0.0;            // the side wall's thickness
};

Measured measure(double xi, double zeta, bool axi) {
  const Case c = Case::from_string(
      "", "t.toml",
      {"fem.backend=\"dealii\"", "geometry.magnet_aspect_ratio=" + std::to_string(xi),
       "fem.capsule_volume_rate=\"" + std::to_string(100 * zeta) + " %\"",
       std::string("geometry.dimension=") + (axi ? "\"axisymmetric\"" : "\"plane-strain\"")});
  const capsule::Parameters p = DealiiBackend::parameters_from(orchestrator::make_fem_setup(c));
  const capsule::CapsuleSolver solver(p);
  const double t = p.geometry.thickness;

  // The cells of the modelled half (counter-clockwise): the capsule's material.
  const auto f = solver.mesh_fields();
  double half = 0.0;
  for (const auto& cell : f.cells) {
    std::vector<Vec2> q;
    for (const unsigned v : cell) q.push_back(f.vertices[v]);
    half += swept_volume(q, axi, t);
  }
  const double capsule = axi ? half : 2 * half;
  // The cavity's wall: plane strain a closed polygon over the whole width, axisymmetric the
  // meridian profile from the axis to the axis (closed along the axis, where x = 0 adds nothing).
  const auto cavity = solver.interface_polygon();
  const double magnet = swept_volume(cavity, axi, t);
  double x_max = 0.0, y_min = INFINITY, y_max = -INFINITY;
  for (const Vec2& v : cavity) {
    x_max = std::max(x_max, v.x);
    y_min = std::min(y_min, v.y);
    y_max = std::max(y_max, v.y);
  }
  const double w = 2 * x_max, h = y_max - y_min;  // axisymmetric: the diameter

  // Elements across the wall: the structured mesh's grid lines beyond the cavity.
  const double eps = 1e-9 * p.geometry.width;
  std::set<double> xs_wall, ys_below, ys_above;
  for (const Vec2& v : f.vertices) {
    if (v.x > x_max + eps) xs_wall.insert(v.x);
    if (v.y < y_min - eps) ys_below.insert(v.y);
    if (v.y > y_max + eps) ys_above.insert(v.y);
  }
  Measured m;
  m.zeta = capsule / (capsule + magnet);
  m.xi = h / w;
  m.magnet_size = axi ? w * w * h : w * h;
  m.solver_capsule = solver.capsule_volume();
  m.meshed_capsule = capsule;
  m.side_wall_elements = static_cast<int>(xs_wall.size());
  // ys below y_min include the bottom face y = 0; those above the cavity include the top face.
  m.lid_elements = static_cast<int>(std::min(ys_below.size(), ys_above.size()));
  m.wall = (p.geometry.width - w) / 2;
  return m;
}

class CapsuleConditions : public ::testing::TestWithParam<bool> {};

TEST_P(CapsuleConditions, XiAndZetaAreThoseStatedOnTheInitialMesh) {
  const bool axi = GetParam();
  const double stated_size =
      axi ? kStatedWidth * kStatedWidth * kStatedHeight : kStatedWidth * kStatedHeight;
  double worst_zeta = 0.0, worst_xi = 0.0, worst_size = 0.0, worst_quadrature = 0.0;
  int fewest_across = 1 << 30;
  for (const double xi : kXi)
    for (const double zeta : kZeta) {
      SCOPED_TRACE("xi = " + std::to_string(xi) + ", zeta = " + std::to_string(zeta));
      const Measured m = measure(xi, zeta, axi);
      worst_zeta = std::max(worst_zeta, std::abs(m.zeta - zeta));
      worst_xi = std::max(worst_xi, std::abs(m.xi / xi - 1));
      worst_size = std::max(worst_size, std::abs(m.magnet_size / stated_size - 1));
      worst_quadrature =
          std::max(worst_quadrature, std::abs(m.solver_capsule / m.meshed_capsule - 1));
      fewest_across = std::min({fewest_across, m.side_wall_elements, m.lid_elements});
      EXPECT_NEAR(m.zeta, zeta, 1e-12);
      EXPECT_NEAR(m.xi / xi, 1.0, 1e-12);
      EXPECT_NEAR(m.magnet_size / stated_size, 1.0, 1e-12);  // the size the case states, kept
      EXPECT_NEAR(m.solver_capsule / m.meshed_capsule, 1.0, 1e-12);
      EXPECT_GE(m.side_wall_elements, capsule::internal::kMinWallElements);
      EXPECT_GE(m.lid_elements, capsule::internal::kMinWallElements);
    }
  std::printf(
      "%s: worst |zeta - stated| %.3g, |xi / stated - 1| %.3g, magnet size %.3g, "
      "quadrature %.3g; fewest elements across the wall %d\n",
      axi ? "axisymmetric" : "plane strain", worst_zeta, worst_xi, worst_size, worst_quadrature,
      fewest_across);
  RecordProperty("worst_zeta_error", std::to_string(worst_zeta));
  RecordProperty("worst_xi_error", std::to_string(worst_xi));
}

// The thinnest walls of the study, zeta = 20 % at xi = 3 and 0.33 (~0.5 mm plane strain, ~0.37 mm
// axisymmetric at the default 0.5 mm elements): without the floor one element across.
TEST_P(CapsuleConditions, TheThinnestWallsHaveElementsAcross) {
  const bool axi = GetParam();
  for (const double xi : {3.0, 0.33}) {
    const Measured m = measure(xi, 0.2, axi);
    std::printf(
        "%s xi = %g, zeta = 20 %%: wall %.4g mm, %d elements across the side wall, %d "
        "across the lids (without the floor: %ld)\n",
        axi ? "axisymmetric" : "plane strain", xi, m.wall * 1e3, m.side_wall_elements,
        m.lid_elements, std::max(1L, std::lround(m.wall / 0.5e-3)));
    EXPECT_GE(m.side_wall_elements, capsule::internal::kMinWallElements) << xi;
    EXPECT_GE(m.lid_elements, capsule::internal::kMinWallElements) << xi;
  }
}

INSTANTIATE_TEST_SUITE_P(Dimensions, CapsuleConditions, ::testing::Values(false, true),
                         [](const auto& i) { return i.param ? "Axisymmetric" : "PlaneStrain"; });

// Bad aspect ratios are refused by the case, naming the key and the range.
TEST(CapsuleConditions, BadAspectRatiosAreRefusedNamingTheKey) {
  for (const std::string bad : {"0", "-1", "1e6", "\"two\""}) {
    try {
      (void)Case::from_string("", "t.toml", {"geometry.magnet_aspect_ratio=" + bad});
      ADD_FAILURE() << bad << " was taken";
    } catch (const CaseError& e) {
      EXPECT_NE(std::string(e.what()).find("geometry.magnet_aspect_ratio"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace mushy::fem
