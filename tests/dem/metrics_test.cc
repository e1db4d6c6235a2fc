// Alignment [2.8], its grid, and the largest inscribed rectangle of crop loss [3.1].
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "dem_service/metrics/alignment.h"
#include "dem_service/metrics/crop.h"
#include "support/random.h"
#include "tests/dem/crop_brute_force.h"

namespace mushy::dem {
namespace {

TEST(Alignment, IsOneForGrainsAcrossTheStrokeAndZeroAlongIt) {
  Particles p;
  p.resize(3);
  EXPECT_DOUBLE_EQ(alignment(p), 1.0);  // angle 0: major axis along x, perpendicular to y
  for (auto& t : p.angle) t = std::numbers::pi / 2;
  EXPECT_NEAR(alignment(p), 0.0, 1e-15);
}

TEST(Alignment, RandomOrientationGivesTwoOverPi) {
  Particles p;
  p.resize(200000);
  Random rng(7);
  for (auto& t : p.angle) t = rng.uniform(0.0, std::numbers::pi);
  // σ of |cos θ| is √(1/2 − 4/π²) ≈ 0.31; 4σ of the mean over 2e5 grains ≈ 0.0028.
  EXPECT_NEAR(alignment(p), 2 / std::numbers::pi, 0.0028);
}

TEST(Alignment, GridBinsByCentre) {
  Particles p;
  p.resize(4);
  p.x = {0.1, 0.9, 0.1, 0.9};
  p.y = {0.1, 0.1, 0.9, 0.9};
  p.angle = {0.0, std::numbers::pi / 2, 0.0, 0.0};
  const Grid g = alignment_grid(p, 2, 2, {0, 0}, {1, 1});
  EXPECT_DOUBLE_EQ(g.alignment[0], 1.0);
  EXPECT_NEAR(g.alignment[1], 0.0, 1e-15);
  EXPECT_EQ(g.count[2], 1u);
  EXPECT_DOUBLE_EQ(g.alignment[3], 1.0);
  const Grid coarse = alignment_grid(p, 3, 1, {0, 0}, {1, 1});
  EXPECT_TRUE(std::isnan(coarse.alignment[1]));  // empty middle column
}

// The grid's solid fraction: Σ π a b of the grains binned in a cell over its area, so the
// area-weighted sum over the grid is the grains' area.
TEST(Alignment, GridSolidFractionAddsUpToTheGrainArea) {
  Particles p;
  p.resize(3);
  p.x = {0.1, 0.2, 0.9};
  p.y = {0.1, 0.3, 0.9};
  p.a = {0.1, 0.05, 0.08};
  p.b = {0.05, 0.05, 0.02};
  const Grid g = alignment_grid(p, 2, 2, {0, 0}, {1, 1});
  const double pi = std::numbers::pi;
  EXPECT_NEAR(g.solid_fraction[0], (pi * 0.1 * 0.05 + pi * 0.05 * 0.05) / 0.25, 1e-15);
  EXPECT_EQ(g.solid_fraction[1], 0.0);
  EXPECT_NEAR(g.solid_fraction[3], pi * 0.08 * 0.02 / 0.25, 1e-15);
  double area = 0.0;
  for (double f : g.solid_fraction) area += f * 0.25;
  EXPECT_NEAR(area, pi * (0.005 + 0.0025 + 0.0016), 1e-15);
}

TEST(Crop, RectangleIsItsOwnLargestRectangle) {
  const std::vector<Vec2> box{{-2, 0}, {2, 0}, {2, 3}, {-2, 3}};
  const Rectangle r = largest_inscribed_rectangle(box, 400);
  EXPECT_NEAR(r.area(), 12.0, 12.0 * 1e-6);
  EXPECT_NEAR(crop_loss(12.0, r), 0.0, 1e-6);
}

TEST(Crop, EllipseGivesTheAnalyticInscribedRectangle) {
  // For x²/A² + y²/B² ≤ 1 the largest axis-aligned rectangle is 2AB (corners at A/√2, B/√2);
  // crop loss 1 − 2/π.
  const double A = 3.0, B = 1.5;
  std::vector<Vec2> poly;
  for (int k = 0; k < 4000; ++k) {
    const double t = 2 * std::numbers::pi * k / 4000;
    poly.push_back({A * std::cos(t), B * std::sin(t)});
  }
  const Rectangle r = largest_inscribed_rectangle(poly, 2000);
  EXPECT_NEAR(r.area() / (2 * A * B), 1.0, 1e-3);
  EXPECT_NEAR(r.hi.x, A / std::sqrt(2.0), 0.01);
  EXPECT_NEAR(crop_loss(std::numbers::pi * A * B, r), 1 - 2 / std::numbers::pi, 1e-3);
}

TEST(Crop, BarrelledCavityLosesItsBulges) {
  // A hexagon: the bulge beyond the top and bottom widths is cropped.
  const std::vector<Vec2> hex{{-1, 0}, {1, 0}, {1.5, 1}, {1, 2}, {-1, 2}, {-1.5, 1}};
  const Rectangle r = largest_inscribed_rectangle(hex, 1000);
  EXPECT_NEAR(r.area(), 4.0, 0.02);  // the 2 × 2 core (wider bands are shorter)
  EXPECT_NEAR(crop_loss(5.0, r), 0.2, 0.01);
}

// Shapes the magnet takes: convex, barrelled, dished (concave dies), pinched and an L; the
// rectangle against the brute force on an 800 x 800 grid, and inside the polygon.
struct CropShape {
  std::string name;
  std::vector<Vec2> polygon;
};

std::vector<Vec2> traced(const std::function<Vec2(double)>& edge, int n, std::vector<Vec2> to) {
  for (int k = 0; k < n; ++k) to.push_back(edge(static_cast<double>(k) / n));
  return to;
}

std::vector<CropShape> crop_shapes() {
  const double pi = std::numbers::pi;
  std::vector<CropShape> s;
  s.push_back({"convex", {{-1, 0}, {0.8, -0.2}, {1.3, 0.6}, {0.9, 1.4}, {-0.6, 1.2}, {-1.2, 0.5}}});
  // Barrelled: the sides bulge by 15 % at mid-height.
  std::vector<Vec2> barrel;
  barrel = traced([&](double t) { return Vec2{1 + 0.15 * std::sin(pi * t), t}; }, 200, barrel);
  barrel = traced(
      [&](double t) {
        return Vec2{-1 - 0.15 * std::sin(pi * (1 - t)), 1 - t};
      },
      200, barrel);
  s.push_back({"barrelled", barrel});
  // Dished: top and bottom sag 15 % towards the middle.
  std::vector<Vec2> dish;
  dish = traced(
      [&](double t) {
        const double x = -1 + 2 * t;
        return Vec2{x, 0.15 * (1 - x * x)};
      },
      200, dish);
  dish = traced(
      [&](double t) {
        const double x = 1 - 2 * t;
        return Vec2{x, 1 - 0.15 * (1 - x * x)};
      },
      200, dish);
  s.push_back({"dished", dish});
  // Pinched: the sides drawn in by 30 % at mid-height.
  std::vector<Vec2> pinch;
  pinch = traced([&](double t) { return Vec2{1 - 0.3 * std::sin(pi * t), t}; }, 200, pinch);
  pinch = traced(
      [&](double t) {
        return Vec2{-1 + 0.3 * std::sin(pi * (1 - t)), 1 - t};
      },
      200, pinch);
  s.push_back({"pinched", pinch});
  s.push_back({"L", {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}}});
  return s;
}

TEST(Crop, LargestRectangleAgreesWithABruteForceOnConvexBarrelledAndConcaveShapes) {
  for (const auto& shape : crop_shapes()) {
    SCOPED_TRACE(shape.name);
    std::vector<testing::BrutePoint> poly;
    double xlo = 1e9, xhi = -1e9, ylo = 1e9, yhi = -1e9;
    for (const Vec2 p : shape.polygon) {
      poly.push_back({p.x, p.y});
      xlo = std::min(xlo, p.x);
      xhi = std::max(xhi, p.x);
      ylo = std::min(ylo, p.y);
      yhi = std::max(yhi, p.y);
    }
    constexpr std::size_t kSamples = 400;
    const Rectangle r = largest_inscribed_rectangle(shape.polygon, kSamples);
    const auto brute = testing::brute_force_rectangle(poly, 800);
    // The grid moves each side of the rectangle by at most half a cell; the search resolves its
    // bottom and top to a height step.
    const double w = r.hi.x - r.lo.x, h = r.hi.y - r.lo.y;
    const double tol = w * brute.cell_h + h * brute.cell_w + w * (yhi - ylo) / (kSamples - 1);
    EXPECT_NEAR(r.area(), brute.area, tol)
        << "brute force " << brute.x0 << ".." << brute.x1 << " x " << brute.y0 << ".." << brute.y1;
    EXPECT_GT(r.area(), 0.3 * (xhi - xlo) * (yhi - ylo));
    // Inside the polygon, up to the search's height step (the section between two sampled
    // heights of a concave side can be narrower than at either).
    const double step = (yhi - ylo) / (kSamples - 1);
    const double x0 = r.lo.x + 2 * step, x1 = r.hi.x - 2 * step;
    const double y0 = r.lo.y + 2 * step, y1 = r.hi.y - 2 * step;
    for (int k = 0; k <= 1000; ++k) {
      const double t = k / 1000.0;
      for (const auto& [x, y] :
           {std::pair{x0 + t * (x1 - x0), y0}, std::pair{x0 + t * (x1 - x0), y1},
            std::pair{x0, y0 + t * (y1 - y0)}, std::pair{x1, y0 + t * (y1 - y0)}})
        ASSERT_TRUE(testing::inside(poly, x, y)) << "(" << x << ", " << y << ")";
    }
  }
}

}  // namespace
}  // namespace mushy::dem
