// Spheroid (and sphere) against a plane: the thesis's construction [4.2–4.8] literally, closed
// forms, dense surface sampling, and invariance under a rigid motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dem_service/shapes/3d/sphere_contact.h"
#include "dem_service/shapes/3d/spheroid_plane.h"
#include "tests/geometry3d/geometry3d_reference.h"

namespace mushy::dem {
namespace {

using testing::random_rotation;
using testing::random_unit;
using testing::sample_surface;

constexpr double kAlpha = 1.67, kR = 1.0;

TEST(PlaneContact, ClosedFormsAlongAndAcrossTheAxis) {
  // Axis vertical, plane z = 0 below the grain: δ = a − height.
  const Spheroid up{{0, 0, 1.5}, {}, kAlpha, kR};
  Contact3D c = contact_spheroid_plane(up, {0, 0, 0}, {0, 0, 3});  // normal need not be unit
  EXPECT_NEAR(c.overlap, kAlpha - 1.5, 1e-14);
  EXPECT_TRUE(c.touching);
  EXPECT_NEAR(c.normal.z, 1.0, 1e-15);
  EXPECT_NEAR(c.point.z, 0.5 * (1.5 - kAlpha), 1e-14);
  // Axis horizontal: δ = b − height.
  const Spheroid flat{{0, 0, 0.9}, Quaternion::from_axis_angle({1, 0, 0}, 1.2), kAlpha, kR};
  const Spheroid lying{{0, 0, 0.9}, Quaternion::from_to({0, 0, 1}, {1, 1, 0}), kAlpha, kR};
  EXPECT_NEAR(contact_spheroid_plane(lying, {0, 0, 0}, {0, 0, 1}).overlap, 0.1, 1e-14);
  EXPECT_GT(contact_spheroid_plane(flat, {0, 0, 0}, {0, 0, 1}).overlap, 0.1);
  // A gap is a negative overlap.
  c = contact_spheroid_plane(up, {0, 0, -1}, {0, 0, 1});
  EXPECT_NEAR(c.overlap, kAlpha - 2.5, 1e-14);
  EXPECT_FALSE(c.touching);
  // Sphere.
  const Contact3D cs = contact_sphere_plane({{0, 0, 0.8}, 1.0}, {0, 0, 0}, {0, 0, 1});
  EXPECT_NEAR(cs.overlap, 0.2, 1e-15);
  EXPECT_NEAR(cs.point.z, -0.1, 1e-15);
}

// The thesis's A, B, C and δ = |BA| − |BC| in the element frame against the support-point form,
// for planes a x + b y + c z + d = 0 of every orientation (either sign of c) at small overlaps.
TEST(PlaneContact, ThesisConstructionMatchesSupportForm) {
  Random rng(31);
  for (int k = 0; k < 500; ++k) {
    const Spheroid s{{0, 0, 0}, {}, kAlpha * kR, kR};
    const Vec3 n_out = random_unit(rng);  // from the centre toward the plane
    const double delta = rng.uniform(-0.3, 0.3) * kR;
    const double dist = support(s, n_out) - delta;  // centre-to-plane distance
    const double scale = rng.uniform(0.2, 5.0) * (rng.uniform() < 0.5 ? -1.0 : 1.0);
    // Plane n_out·x = dist, written with an arbitrary scale and sign.
    const double a = scale * n_out.x, b = scale * n_out.y, c = scale * n_out.z, d = -scale * dist;
    const ThesisPlaneContact th = thesis_plane_contact(kAlpha, kR, a, b, c, d);
    const Contact3D ref = contact_spheroid_plane(s, dist * n_out, -n_out);
    EXPECT_NEAR(th.overlap, ref.overlap, 1e-12) << k;
    EXPECT_NEAR(th.overlap, delta, 1e-12) << k;
    EXPECT_NEAR(norm(th.A - (ref.point - 0.5 * ref.overlap * ref.normal)), 0.0, 1e-12) << k;
    EXPECT_NEAR(dot(th.normal, ref.normal), 1.0, 1e-12) << k;  // [4.16, 4.17]
    EXPECT_NEAR(th.B.x, 0.0, 0.0);
    EXPECT_NEAR(std::abs(a * th.C.x + b * th.C.y + c * th.C.z + d), 0.0, 1e-12);  // C on the plane
  }
}

TEST(PlaneContact, AgainstSurfaceSampling) {
  Random rng(32);
  for (int k = 0; k < 10; ++k) {
    const Spheroid s{{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)},
                     random_rotation(rng),
                     rng.uniform(0.5, 3.0),
                     1.0};
    const Vec3 n = random_unit(rng);
    const Vec3 p = s.centre - (support(s, -n) - rng.uniform(-0.2, 0.5)) * n;
    double deepest = -1e300;
    for (const Vec3& x : sample_surface(s, 500, 1000)) deepest = std::max(deepest, dot(p - x, n));
    const Contact3D c = contact_spheroid_plane(s, p, n);
    EXPECT_LE(deepest, c.overlap + 1e-12);
    EXPECT_NEAR(c.overlap, deepest, 2e-5);
  }
}

TEST(PlaneContact, InvariantUnderRigidMotion) {
  Random rng(33);
  const Spheroid s{{0.1, 0.2, 1.4}, random_rotation(rng), kAlpha, kR};
  const Contact3D c = contact_spheroid_plane(s, {0, 0, 0}, {0, 0, 1});
  for (int k = 0; k < 20; ++k) {
    const Quaternion g = random_rotation(rng);
    const Vec3 shift = random_unit(rng) * 5.0;
    const Spheroid m{rotate(g, s.centre) + shift, g * s.orientation, s.a, s.b};
    const Contact3D cm = contact_spheroid_plane(m, shift, rotate(g, {0, 0, 1}));
    EXPECT_NEAR(cm.overlap, c.overlap, 1e-13);
    EXPECT_NEAR(norm(cm.point - (rotate(g, c.point) + shift)), 0.0, 1e-12);
  }
}

TEST(PlaneContact, ZeroNormalThrows) {
  const Spheroid s{{0, 0, 1}, {}, kAlpha, kR};
  EXPECT_THROW(contact_spheroid_plane(s, {0, 0, 0}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(contact_sphere_plane({{0, 0, 0}, 1}, {0, 0, 0}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(thesis_plane_contact(kAlpha, kR, 0, 0, 0, 1), std::invalid_argument);
  // The message names the routine and all three components (the check is shared with 2D).
  try {
    contact_sphere_plane({{0, 0, 0}, 1}, {0, 0, 0}, {0, 0, std::nan("")});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "contact_sphere_plane: inward_normal must be a finite non-zero vector (got (0, 0, "
              "nan))");
  }
}

}  // namespace
}  // namespace mushy::dem
