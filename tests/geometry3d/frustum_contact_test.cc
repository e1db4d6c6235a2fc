// Grains against a revolved wall (frustum segments and ring edges): closed forms for spheres and
// for a spheroid with its axis radial, brute-force sampling for random spheroids, invariance
// under rotations about the axis, and input checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "dem_service/shapes/3d/frustum.h"
#include "tests/geometry3d/geometry3d_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::random_rotation;
using testing::sample_surface;

constexpr double kAlpha = 1.67;
const GeometryOptions kOpt;

Vec2 meridian(Vec3 x) {
  return {std::hypot(x.x, x.y), x.z};
}

TEST(FrustumContact, SphereClosedForms) {
  // Cylinder r = 10 (cavity side wall), sphere of radius 1 at ρ = 9.2: δ = 0.2.
  const FrustumSegment wall = make_frustum({10, 0}, {10, 20}, {-3, 0});
  const double phi = 0.7;
  const Sphere s{{9.2 * std::cos(phi), 9.2 * std::sin(phi), 5}, 1.0};
  const Contact3D c = contact_frustum(s, wall);
  EXPECT_NEAR(c.overlap, 0.2, 1e-13);
  EXPECT_NEAR(norm(c.normal - Vec3{-std::cos(phi), -std::sin(phi), 0}), 0.0, 1e-14);
  EXPECT_NEAR(meridian(c.point).x, 10.1, 1e-13);  // between 10.2 (grain) and 10 (wall)
  // Outside the segment's z range: empty record.
  EXPECT_FALSE(contact_frustum(Sphere{{9.2, 0, 21}, 1.0}, wall).touching);
  // The bottom z = 0 (r from 0 to 10), a sphere on the axis.
  const FrustumSegment bottom = make_frustum({0, 0}, {10, 0}, {0, 1});
  EXPECT_NEAR(contact_frustum(Sphere{{0, 0, 0.9}, 1.0}, bottom).overlap, 0.1, 1e-15);
  // A cone, against the distance to sampled points of the revolved segment.
  const FrustumSegment cone = make_frustum({4, 0}, {8, 4}, {-1, 1});
  const Sphere sc{{5.0, 1.0, 2.5}, 1.0};
  double dmin = 1e300;
  for (int k = 0; k <= 2000; ++k)
    for (int m = 0; m < 2000; ++m) {
      const double t = k / 2000.0, psi = 2 * kPi * m / 2000.0;
      const double r = 4 + 4 * t, z = 4 * t;
      dmin = std::min(dmin, norm(sc.centre - Vec3{r * std::cos(psi), r * std::sin(psi), z}));
    }
  EXPECT_NEAR(contact_frustum(sc, cone).overlap, 1.0 - dmin, 1e-5);
  // Ring edge: circle r = 5 at z = 3, centre at ρ = 5.6, z = 3.8: distance 1, δ = 1.1 − 1.
  const Contact3D ring = contact_ring(Sphere{{0, 5.6, 3.8}, 1.1}, make_ring(5, 3));
  EXPECT_NEAR(ring.overlap, 0.1, 1e-14);
  EXPECT_NEAR(norm(ring.normal - Vec3{0, 0.6, 0.8}), 0.0, 1e-14);
}

TEST(FrustumContact, SpheroidWithRadialAxisInACylinder) {
  // The deepest point is the tip: δ = ρ + a − R, exact.
  const FrustumSegment wall = make_frustum({10, -5}, {10, 5}, {-1, 0});
  for (const double phi : {0.0, 0.3, 2.0, -2.5}) {
    const Vec3 radial{std::cos(phi), std::sin(phi), 0};
    const Spheroid s{8.4 * radial, Quaternion::from_to({0, 0, 1}, radial), kAlpha, 1.0};
    const Contact3D c = contact_frustum(s, wall, kOpt);
    EXPECT_TRUE(c.converged);
    EXPECT_NEAR(c.overlap, 8.4 + kAlpha - 10, 1e-12);
    EXPECT_NEAR(norm(c.normal + radial), 0.0, 1e-12);
  }
}

// Brute force: the largest distance of a sampled surface point beyond the generator line in its
// own meridian half-plane (the exact penetration into a surface of revolution).
double sampled_depth(const Spheroid& s, const FrustumSegment& f) {
  double best = -1e300;
  for (const Vec3& x : sample_surface(s, 600, 1200))
    best = std::max(best, -dot(meridian(x) - f.p0, f.inward));
  return best;
}

TEST(FrustumContact, RandomSpheroidsAgainstSampling) {
  Random rng(51);
  const FrustumSegment walls[3] = {make_frustum({12, -10}, {12, 10}, {-1, 0}),  // cylinder
                                   make_frustum({6, -8}, {14, 8}, {-2, 1}),     // cone (cavity)
                                   make_frustum({0, 3}, {15, 3}, {0, -1})};     // lid
  for (int k = 0; k < 12; ++k) {
    const FrustumSegment& f = walls[k % 3];
    const Spheroid probe{{0, 0, 0}, random_rotation(rng), kAlpha, 1.0};
    // Put the grain at a random azimuth, with its deepest point ~0.05 into the wall.
    const double psi = rng.uniform(-kPi, kPi), t = rng.uniform(0.3, 0.7);
    const Vec2 m = f.p0 + t * (f.p1 - f.p0) + (1.0 - rng.uniform(0.0, 0.1)) * f.inward;
    const Vec3 n = meridian_vector(f.inward, psi);
    const Vec3 foot{m.x * std::cos(psi), m.x * std::sin(psi), m.y};
    Spheroid s = probe;
    s.centre = foot + support(probe, -n) * n;  // about 0.95 + tangency from the wall
    const Contact3D c = contact_frustum(s, f, kOpt);
    const double ref = sampled_depth(s, f);
    EXPECT_TRUE(c.converged) << k;
    EXPECT_LE(c.iterations, 12) << k;
    EXPECT_LE(ref, c.overlap + 1e-10) << k;
    EXPECT_NEAR(c.overlap, ref, 5e-5) << k;
  }
}

TEST(FrustumContact, InvariantUnderRotationAboutTheAxis) {
  Random rng(52);
  const FrustumSegment f = make_frustum({6, -8}, {14, 8}, {-2, 1});
  const Spheroid s{{9.0, 1.0, 0.5}, random_rotation(rng), kAlpha, 1.0};
  const Contact3D c = contact_frustum(s, f, kOpt);
  for (const double t : {0.5, 2.0, -1.0}) {
    const Quaternion g = Quaternion::from_axis_angle({0, 0, 1}, t);
    const Contact3D m =
        contact_frustum(Spheroid{rotate(g, s.centre), g * s.orientation, s.a, s.b}, f, kOpt);
    EXPECT_NEAR(m.overlap, c.overlap, 1e-12);
    EXPECT_NEAR(norm(m.normal - rotate(g, c.normal)), 0.0, 1e-10);
  }
}

TEST(FrustumContact, SpheroidRingAgainstSampling) {
  Random rng(53);
  const RingEdge ring = make_ring(10, 2);
  for (int k = 0; k < 6; ++k) {
    const double phi = rng.uniform(-kPi, kPi);
    const Spheroid probe{{0, 0, 0}, random_rotation(rng), kAlpha, 1.0};
    // Centre so that the ring point q at φ lies 0.1 inside, along the inward normal at the
    // grain's surface point X0 whose outward normal is −dir (dir a random meridian direction).
    const double th = rng.uniform(0.2, 1.3);
    const Vec3 dir{std::cos(th) * std::cos(phi), std::cos(th) * std::sin(phi), std::sin(th)};
    const Vec3 q{10 * std::cos(phi), 10 * std::sin(phi), 2};
    Spheroid s = probe;
    s.centre = q - support_point(probe, -dir) - 0.1 * dir;
    const Contact3D c = contact_ring(s, ring, kOpt);
    // Brute force: depth of sampled ring points (distance to sampled surface points).
    const std::vector<Vec3> pts = sample_surface(s, 300, 600);
    double best = -1e300;
    for (int m = -200; m <= 200; ++m) {
      const double psi = phi + 0.4 * m / 200.0;
      const Vec3 p{10 * std::cos(psi), 10 * std::sin(psi), 2};
      if (!contains(s, p)) continue;
      double d = 1e300;
      for (const Vec3& x : pts) d = std::min(d, norm(x - p));
      best = std::max(best, d);
    }
    EXPECT_TRUE(c.converged) << k;
    EXPECT_TRUE(c.touching) << k;
    EXPECT_GE(c.overlap, 0.1 - 1e-12) << k;  // at least the constructed point's depth
    EXPECT_NEAR(c.overlap, best, 2e-3) << k;
  }
}

TEST(FrustumContact, BadInputThrows) {
  EXPECT_THROW(make_frustum({1, 0}, {1, 0}, {-1, 0}), std::invalid_argument);
  EXPECT_THROW(make_frustum({-1, 0}, {1, 0}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(make_frustum({1, 0}, {1, 2}, {0, 1}), std::invalid_argument);  // not perpendicular
  EXPECT_THROW(make_ring(-1, 0), std::invalid_argument);
  try {
    make_frustum({1, 0}, {1, 2}, {0, 1});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("perpendicular to p1 - p0"), std::string::npos);
  }
}

}  // namespace
}  // namespace mushy::dem
