// Spheroid primitives against dense surface sampling and closed forms: support function and
// point, shape matrix and its inverse, axis point of a normal, nearest surface point, shadows.
#include "dem_service/shapes/3d/spheroid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "tests/geometry3d/geometry3d_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::random_rotation;
using testing::random_unit;
using testing::sample_surface;

Spheroid random_spheroid(Random& rng, double a, double b) {
  return {{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, random_rotation(rng), a, b};
}

class Shapes : public ::testing::TestWithParam<double> {};  // parameter: a / b
INSTANTIATE_TEST_SUITE_P(AspectRatios, Shapes, ::testing::Values(1.67, 1.0, 0.5, 3.0));

TEST_P(Shapes, SupportMatchesSampledSurface) {
  Random rng(21);
  const Spheroid s = random_spheroid(rng, GetParam(), 1.0);
  const std::vector<Vec3> pts = sample_surface(s, 400, 800);
  for (int k = 0; k < 20; ++k) {
    const Vec3 u = random_unit(rng);
    double best = -1e300;
    for (const Vec3& p : pts) best = std::max(best, dot(p - s.centre, u));
    const double h = support(s, u);
    EXPECT_LE(best, h + 1e-12);
    EXPECT_NEAR(best, h, 1e-4);
    const Vec3 x = support_point(s, 2.5 * u);  // any length
    EXPECT_NEAR(shape_value(s, x), 1.0, 1e-13);
    EXPECT_NEAR(dot(x - s.centre, u), h, 1e-13);
    const Vec3 n = normal_at_point(s, x);
    EXPECT_NEAR(dot(n, u), 1.0, 1e-13);
  }
}

TEST_P(Shapes, ShapeMatrixAndClosedFormInverse) {
  Random rng(22);
  const Spheroid s = random_spheroid(rng, GetParam(), 0.7);
  const Mat3 m = shape_matrix(s), mi = inverse_shape_matrix(s);
  const Mat3 id = m * mi;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(id.m[r][c], r == c ? 1.0 : 0.0, 1e-13);
  // Against R diag(1/b², 1/b², 1/a²) Rᵀ.
  const Mat3 rot = to_matrix(s.orientation);
  Mat3 d;
  d.m[0][0] = d.m[1][1] = 1.0 / (s.b * s.b);
  d.m[2][2] = 1.0 / (s.a * s.a);
  const Mat3 ref = rot * d * rot.transposed();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.m[r][c], ref.m[r][c], 1e-13);
  for (const Vec3& p : sample_surface(s, 10, 10)) {
    const Vec3 l = p - s.centre;
    EXPECT_NEAR(dot(l, m * l), 1.0, 1e-13);
  }
}

TEST_P(Shapes, AxisPointLiesOnTheNormalAndTheAxis) {
  Random rng(23);
  const Spheroid s = random_spheroid(rng, GetParam(), 1.0);
  for (const Vec3& x : sample_surface(s, 12, 12)) {
    const Vec3 b = axis_point(s, x);
    const Vec3 n = normal_at_point(s, x);
    EXPECT_NEAR(norm(cross(b - s.centre, axis(s))), 0.0, 1e-12);  // on the axis
    EXPECT_NEAR(norm(cross(x - b, n)), 0.0, 1e-12);               // on the normal line
  }
}

TEST_P(Shapes, ClosestSurfacePointAgainstSampling) {
  Random rng(24);
  const Spheroid s = random_spheroid(rng, GetParam(), 1.0);
  const std::vector<Vec3> pts = sample_surface(s, 600, 1200);
  const double rb = bounding_radius(s);
  for (int k = 0; k < 12; ++k) {
    // Half the points inside, half outside.
    const Vec3 p = s.centre + random_unit(rng) * (rng.uniform(0.05, 2.0) * rb);
    double best = 1e300;
    for (const Vec3& q : pts) best = std::min(best, norm(q - p));
    const Vec3 x = closest_surface_point(s, p);
    EXPECT_NEAR(shape_value(s, x), 1.0, 1e-12);
    // Never farther than a sample; as near as the grid's resolution allows (a grid spacing
    // h = π rb / 600 lets the nearest sample be up to ~h²/(8 d) + h/2·… farther at distance d).
    EXPECT_LE(norm(x - p), best + 1e-12);
    EXPECT_NEAR(norm(x - p), best, 2e-3 * rb);
    EXPECT_NEAR(std::abs(signed_distance(s, p)), norm(x - p), 1e-15);
    // Stationary: p − x along the surface normal at x.
    EXPECT_NEAR(norm(cross(p - x, normal_at_point(s, x))), 0.0, 1e-12 * rb);
    EXPECT_EQ(signed_distance(s, p) < 0.0, contains(s, p));
  }
}

TEST(Spheroid, ClosestPointOnTheAxisInsideTheEvolute) {
  // Prolate, a = 2, b = 1, point on the axis at z0 = 0.3 < (a² − b²)/a = 1.5: the nearest points
  // form a circle at z = a² z0 / (a² − b²) = 0.4 of radius b √(1 − (z/a)²).
  const Spheroid s{{0, 0, 0}, {}, 2.0, 1.0};
  const Vec3 x = closest_surface_point(s, {0, 0, 0.3});
  EXPECT_NEAR(x.z, 0.4, 1e-14);
  EXPECT_NEAR(std::hypot(x.x, x.y), std::sqrt(1.0 - 0.04), 1e-14);
  // Beyond the cusp the tip is nearest.
  const Vec3 tip = closest_surface_point(s, {0, 0, 1.7});
  EXPECT_NEAR(tip.z, 2.0, 1e-14);
}

TEST(Spheroid, ShadowAndProjectedLength) {
  Random rng(25);
  const Spheroid s = random_spheroid(rng, 1.67, 1.0);
  for (int k = 0; k < 10; ++k) {
    const Vec3 d = random_unit(rng);
    const Shadow sh = projected_semi_axes(s, d);
    // The shadow's extents are the support function over directions perpendicular to d.
    const Vec3 t1 = any_perpendicular(d), t2 = cross(d, t1);
    double hmax = 0, hmin = 1e300;
    for (int m = 0; m < 3600; ++m) {
      const double t = 2 * kPi * m / 3600;
      const double h = support(s, std::cos(t) * t1 + std::sin(t) * t2);
      hmax = std::max(hmax, h);
      hmin = std::min(hmin, h);
    }
    EXPECT_NEAR(std::max(sh.semi_axis_1, sh.semi_axis_2), hmax, 1e-6);
    EXPECT_NEAR(std::min(sh.semi_axis_1, sh.semi_axis_2), hmin, 1e-6);
    EXPECT_NEAR(projected_length(s, d), 2 * hmax, 2e-6);
  }
  // Moving along the axis: the shadow is the b-circle; across it: length 2a.
  const Spheroid z{{0, 0, 0}, {}, 1.67, 1.0};
  EXPECT_NEAR(projected_length(z, {0, 0, 1}), 2.0, 1e-15);
  EXPECT_NEAR(projected_length(z, {1, 0, 0}), 3.34, 1e-15);
  EXPECT_NEAR(volume(z), 4.0 / 3.0 * kPi * 1.67, 1e-14);
}

TEST(Spheroid, BadInputThrows) {
  EXPECT_THROW(check_spheroid({{0, 0, 0}, {}, 0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(check_spheroid({{0, 0, 0}, {1.1, 0, 0, 0}, 1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(check_spheroid({{std::nan(""), 0, 0}, {}, 1.0, 1.0}), std::invalid_argument);
  EXPECT_NO_THROW(check_spheroid({{0, 0, 0}, {}, 1.67, 1.0}));
  EXPECT_THROW(check_sphere({{0, 0, 0}, -1.0}), std::invalid_argument);
  try {
    check_spheroid({{0, 0, 0}, {}, -1.0, 1.0});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("a > 0 and b > 0"), std::string::npos);
  }
}

}  // namespace
}  // namespace mushy::dem
