// Ellipse against a line (die), a segment and a corner.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "dem_service/shapes/2d/ellipse_wall.h"
#include "tests/geometry/geometry_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::unit;

// −min over dense boundary samples of (x − p)·n: the depth below the line.
double sampled_depth(const Ellipse& e, Vec2 p, Vec2 n) {
  double m = 1e300;
  for (const Vec2& x : testing::polygon(e, 20000)) m = std::min(m, dot(x - p, n));
  return -m;
}

TEST(WallContact, LineHandValue) {
  // Tilted grain resting on the floor y = 0: depth = sqrt(a² sin²φ + b² cos²φ) − c_y.
  const double phi = 0.5;
  const Ellipse e{{1.0, 1.2}, phi, 2.0, 1.0};
  const Contact2D c = contact_line(e, {-4.0, 0.0}, {0.0, 2.0});
  const double h = std::sqrt(4.0 * std::sin(phi) * std::sin(phi) + std::cos(phi) * std::cos(phi));
  EXPECT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, h - 1.2, 1e-14);
  EXPECT_NEAR(c.normal.x, 0.0, 1e-15);
  EXPECT_NEAR(c.normal.y, 1.0, 1e-15);
  const Vec2 deepest = support_point(e, {0.0, -1.0});
  EXPECT_NEAR(c.point.x, deepest.x, 1e-14);
  EXPECT_NEAR(c.point.y, 0.5 * deepest.y, 1e-14);  // halfway between deepest point and y = 0
  // Lifted clear of the floor: a gap, not touching.
  Ellipse up = e;
  up.centre.y = 3.0;
  const Contact2D g = contact_line(up, {0.0, 0.0}, {0.0, 1.0});
  EXPECT_FALSE(g.touching);
  EXPECT_NEAR(g.overlap, h - 3.0, 1e-14);
  EXPECT_THROW(contact_line(e, {0.0, 0.0}, {0.0, 0.0}), std::invalid_argument);
}

TEST(WallContact, LineMatchesSampling) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi);
  for (int t = 0; t < 20; ++t) {
    const Ellipse e{{0.3, 0.1}, ang(rng), 2.5, 0.9};
    const Vec2 n = unit(ang(rng));
    const Vec2 p = e.centre - 1.5 * n + 3.0 * perp(n);
    const Contact2D c = contact_line(e, p, n);
    EXPECT_NEAR(c.overlap, sampled_depth(e, p, n), 1e-6);
    // The point is on the normal line halfway: δ/2 below the line.
    EXPECT_NEAR(dot(c.point - p, n), -0.5 * c.overlap, 1e-12);
  }
}

TEST(WallContact, SegmentInsideAndOutsideRange) {
  const Ellipse e{{0.0, 0.9}, 0.3, 2.0, 1.0};
  const Vec2 n{0.0, 1.0};
  const Vec2 deepest = support_point(e, -n);  // x slightly right of 0 for this tilt
  const Contact2D line = contact_line(e, {0.0, 0.0}, n);
  ASSERT_TRUE(line.touching);
  // Segment covering the deepest point: identical to the line.
  const Contact2D in = contact_segment(e, {-1.0, 0.0}, {1.0, 0.0}, n);
  EXPECT_TRUE(in.touching);
  EXPECT_NEAR(in.overlap, line.overlap, 1e-15);
  EXPECT_NEAR(norm(in.point - line.point), 0.0, 1e-15);
  // Segment ending just before the deepest point: no line contact.
  const Contact2D out = contact_segment(e, {-1.0, 0.0}, {deepest.x - 1e-3, 0.0}, n);
  EXPECT_FALSE(out.touching);
  EXPECT_EQ(out.overlap, 0.0);
  // Reversed end points give the same answer.
  const Contact2D rev = contact_segment(e, {1.0, 0.0}, {-1.0, 0.0}, n);
  EXPECT_NEAR(rev.overlap, line.overlap, 1e-15);
  EXPECT_THROW(contact_segment(e, {-1.0, 0.0}, {1.0, 0.0}, {0.6, 0.8}), std::invalid_argument);
  EXPECT_THROW(contact_segment(e, {1.0, 0.0}, {1.0, 0.0}, n), std::invalid_argument);
}

TEST(WallContact, CornerInsideEllipse) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), rad(0.5, 0.99);
  const Ellipse e{{2.0, -1.0}, 0.7, 2.2, 0.8};
  const auto boundary = testing::polygon(e, 40000);
  for (int t = 0; t < 30; ++t) {
    // A corner inside, near the boundary (the usual case) or deeper.
    const Vec2 l = rad(rng) * unit(ang(rng));
    const Vec2 p = e.centre + from_local(major_axis(e), Vec2{e.a * l.x, e.b * l.y});
    const Contact2D c = contact_vertex(e, p);
    double best = 1e300;
    for (const Vec2& x : boundary) best = std::min(best, norm(x - p));
    EXPECT_TRUE(c.touching);
    EXPECT_NEAR(c.overlap, best, 1e-5);
    EXPECT_LE(c.overlap, best + 1e-12);
    // Pushing the grain by δ along the normal brings its boundary onto the corner.
    Ellipse moved = e;
    moved.centre += c.overlap * c.normal;
    const Vec2 m = to_local(major_axis(moved), p - moved.centre);
    EXPECT_NEAR(m.x * m.x / (e.a * e.a) + m.y * m.y / (e.b * e.b), 1.0, 1e-9);
    // The point is halfway between the corner and the boundary point.
    EXPECT_NEAR(norm(c.point - p), 0.5 * c.overlap, 1e-12);
  }
  // A corner outside reports the gap as a negative overlap, normal still from corner to grain.
  const Vec2 out = e.centre + 3.0 * major_axis(e);
  const Contact2D g = contact_vertex(e, out);
  EXPECT_FALSE(g.touching);
  EXPECT_NEAR(g.overlap, -0.8, 1e-12);
  EXPECT_NEAR(norm(g.normal + major_axis(e)), 0.0, 1e-12);
}

}  // namespace
}  // namespace mushy::dem
