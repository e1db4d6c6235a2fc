// The ellipse primitives against sampling and hand values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "dem_service/shapes/2d/ellipse.h"
#include "tests/geometry/geometry_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::unit;

TEST(Support, MatchesDenseBoundarySampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), alpha(1.0, 4.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Ellipse e{{0.3, -1.2}, ang(rng), 0.0, 0.5};
    Ellipse f = e;
    f.a = f.b * alpha(rng);
    const Vec2 u = unit(ang(rng));
    double best = -1e300;
    Vec2 best_x;
    const int n = 20000;
    for (int k = 0; k < n; ++k) {
      const Vec2 x = point_at(f, 2.0 * kPi * k / n);
      const double v = dot(x - f.centre, u);
      if (v > best) {
        best = v;
        best_x = x;
      }
    }
    const double h = support(f, u);
    EXPECT_GE(h, best - 1e-12);  // sampling can only under-estimate the max
    EXPECT_NEAR(h, best, 1e-6);
    const Vec2 x = support_point(f, u);
    EXPECT_NEAR(dot(x - f.centre, u), h, 1e-12);
    EXPECT_NEAR(norm(x - best_x), 0.0, 2e-3);
    // The support point lies on the boundary and its outward normal is u.
    EXPECT_NEAR(norm(normal_at_point(f, x) - u), 0.0, 1e-12);
    EXPECT_NEAR(norm(normal_at(f, theta_facing(f, u)) - u), 0.0, 1e-12);
    EXPECT_NEAR(norm(point_at(f, theta_facing(f, u)) - x), 0.0, 1e-12);
  }
}

TEST(Support, HandValuesAndHomogeneity) {
  const Ellipse e{{1.0, 2.0}, kPi / 2.0, 3.0, 1.0};  // major axis along y
  EXPECT_NEAR(support(e, {0.0, 1.0}), 3.0, 1e-14);
  EXPECT_NEAR(support(e, {1.0, 0.0}), 1.0, 1e-14);
  EXPECT_NEAR(support(e, {2.0, 0.0}), 2.0, 1e-14);
  EXPECT_NEAR(norm(support_point(e, {0.0, -5.0}) - Vec2{1.0, -1.0}), 0.0, 1e-14);
  // Width perpendicular to a direction: L_3 of [2.6].
  EXPECT_NEAR(projected_length(e, {0.0, 1.0}), 2.0, 1e-14);  // moving along the major axis
  EXPECT_NEAR(projected_length(e, {1.0, 0.0}), 6.0, 1e-14);
  const Vec2 d = unit(0.4);
  EXPECT_NEAR(projected_length(e, d), 2.0 * std::sqrt(9.0 * d.x * d.x + d.y * d.y), 1e-13);
}

TEST(Support, BoundingCircles) {
  const Ellipse i{{0.0, 0.0}, 0.0, 2.0, 1.0};
  Ellipse j{{3.9, 0.0}, 1.0, 2.0, 0.5};
  EXPECT_TRUE(bounding_circles_overlap(i, j));
  j.centre = {0.0, 4.0};
  EXPECT_FALSE(bounding_circles_overlap(i, j));  // touching circles do not count
}

TEST(Support, CheckEllipseRejectsBadAxes) {
  EXPECT_NO_THROW(check_ellipse({{0, 0}, 0.0, 1.0, 1.0}));
  EXPECT_THROW(check_ellipse({{0, 0}, 0.0, 1.0, 2.0}), std::invalid_argument);  // a < b
  EXPECT_THROW(check_ellipse({{0, 0}, 0.0, 1.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(check_ellipse({{0, 0}, NAN, 1.0, 1.0}), std::invalid_argument);
  try {
    check_ellipse({{0, 0}, 0.0, 1.0, 2.0});
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("a >= b > 0"), std::string::npos) << ex.what();
  }
}

// Closest boundary point against dense sampling, inside and outside, and on the axes.
TEST(ClosestBoundaryPoint, MatchesSampling) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), rad(0.0, 2.5);
  const Ellipse e{{0.5, 0.5}, 0.3, 2.0, 0.8};
  const int n = 40000;
  const auto samples = testing::polygon(e, n);
  auto check = [&](Vec2 p) {
    double best = 1e300;
    for (const Vec2& x : samples) best = std::min(best, norm(x - p));
    const Vec2 q = closest_boundary_point(e, p);
    const Vec2 l = to_local(major_axis(e), q - e.centre);
    EXPECT_NEAR(l.x * l.x / (e.a * e.a) + l.y * l.y / (e.b * e.b), 1.0, 1e-12);
    EXPECT_LE(norm(q - p), best + 1e-12);
    EXPECT_NEAR(norm(q - p), best, 1e-5);
  };
  for (int t = 0; t < 100; ++t) check(e.centre + rad(rng) * unit(ang(rng)));
  const Vec2 e1 = major_axis(e), e2 = perp(e1);
  check(e.centre);
  check(e.centre + 0.5 * e1);  // on the major axis, inside the evolute
  check(e.centre + 1.9 * e1);  // on the major axis, near the end
  check(e.centre + 3.0 * e1);  // outside, on the axis
  check(e.centre - 0.3 * e2);  // on the minor axis
}

}  // namespace
}  // namespace mushy::dem
