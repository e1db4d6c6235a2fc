// Quaternion algebra: rotation by axis-angle, composition, conjugate, matrix round trip,
// normalisation, and the body axis used by the spheroids.
#include "support/quaternion.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "support/random.h"
#include "tests/geometry3d/geometry3d_reference.h"

namespace mushy {
namespace {

using dem::testing::kPi;
using dem::testing::random_rotation;
using dem::testing::random_unit;

void expect_vec(Vec3 a, Vec3 b, double tol = 1e-13) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Quaternion, AxisAngleRotatesRightHanded) {
  const Quaternion q = Quaternion::from_axis_angle({0, 0, 2}, kPi / 2);  // axis need not be unit
  expect_vec(rotate(q, {1, 0, 0}), {0, 1, 0});
  expect_vec(rotate(q, {0, 1, 0}), {-1, 0, 0});
  expect_vec(rotate(q, {0, 0, 1}), {0, 0, 1});
  const Quaternion p = Quaternion::from_axis_angle({1, 1, 1}, 2 * kPi / 3);  // cycles x->y->z
  expect_vec(rotate(p, {1, 0, 0}), {0, 1, 0});
  expect_vec(rotate(p, {0, 1, 0}), {0, 0, 1});
}

TEST(Quaternion, CompositionIsSequentialRotation) {
  Random rng(11);
  for (int k = 0; k < 200; ++k) {
    const Quaternion p = random_rotation(rng), q = random_rotation(rng);
    const Vec3 v = random_unit(rng) * 3.0;
    expect_vec(rotate(p * q, v), rotate(p, rotate(q, v)), 1e-12);
    // The same for matrices.
    const Mat3 m = to_matrix(p) * to_matrix(q), mq = to_matrix(p * q);
    for (int r = 0; r < 3; ++r) expect_vec(m.row(r), mq.row(r), 1e-12);
    EXPECT_NEAR(norm(p * q), 1.0, 1e-14);
  }
  // Two quarter turns about z are a half turn.
  const Quaternion quarter = Quaternion::from_axis_angle({0, 0, 1}, kPi / 2);
  expect_vec(rotate(quarter * quarter, {1, 0, 0}), {-1, 0, 0});
}

TEST(Quaternion, ConjugateInvertsAndRotationPreservesGeometry) {
  Random rng(12);
  for (int k = 0; k < 200; ++k) {
    const Quaternion q = random_rotation(rng);
    const Vec3 u = random_unit(rng), v = random_unit(rng) * 2.0;
    expect_vec(rotate_inverse(q, rotate(q, v)), v, 1e-13);
    const Quaternion id = q * conjugate(q);
    EXPECT_NEAR(id.w, 1.0, 1e-14);
    EXPECT_NEAR(norm(id.vec()), 0.0, 1e-14);
    EXPECT_NEAR(norm(rotate(q, v)), norm(v), 1e-13);
    EXPECT_NEAR(dot(rotate(q, u), rotate(q, v)), dot(u, v), 1e-13);
    expect_vec(rotate(q, cross(u, v)), cross(rotate(q, u), rotate(q, v)), 1e-13);
    expect_vec(body_z(q), rotate(q, {0, 0, 1}), 1e-14);
  }
}

TEST(Quaternion, MatrixRoundTrip) {
  Random rng(13);
  for (int k = 0; k < 1000; ++k) {
    Quaternion q = random_rotation(rng);
    if (q.w < 0) q = q * -1.0;  // from_matrix returns w >= 0
    const Mat3 m = to_matrix(q);
    EXPECT_NEAR(m.determinant(), 1.0, 1e-13);
    const Mat3 mtm = m.transposed() * m;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(mtm.m[r][c], r == c ? 1.0 : 0.0, 1e-14);
    const Quaternion back = Quaternion::from_matrix(m);
    EXPECT_NEAR(back.w, q.w, 1e-12);
    EXPECT_NEAR(back.x, q.x, 1e-12);
    EXPECT_NEAR(back.y, q.y, 1e-12);
    EXPECT_NEAR(back.z, q.z, 1e-12);
  }
  // The half-turn branches (trace = −1), where a naive formula divides by zero.
  for (const Vec3 a : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{1, 1, 0}}) {
    const Quaternion q = Quaternion::from_axis_angle(a, kPi);
    const Quaternion back = Quaternion::from_matrix(to_matrix(q));
    const Vec3 v{0.3, -0.7, 0.2};
    expect_vec(rotate(back, v), rotate(q, v), 1e-13);
  }
}

TEST(Quaternion, NormalisationAndFromTo) {
  const Quaternion q = normalized(Quaternion{2, 1, -1, 0.5});
  EXPECT_NEAR(norm(q), 1.0, 1e-15);
  // A drifting quaternion no longer rotates rigidly; normalising restores a pure rotation.
  const Quaternion drift = q * 1.01;
  EXPECT_GT(std::abs(norm(rotate(drift, {1, 0, 0})) - 1.0), 1e-3);
  EXPECT_NEAR(norm(rotate(normalized(drift), {1, 0, 0})), 1.0, 1e-15);
  Random rng(14);
  for (int k = 0; k < 100; ++k) {
    const Vec3 f = random_unit(rng), t = random_unit(rng);
    expect_vec(rotate(Quaternion::from_to(f, t), f), t, 1e-12);
  }
  expect_vec(rotate(Quaternion::from_to({0, 0, 1}, {0, 0, -1}), {0, 0, 1}), {0, 0, -1}, 1e-12);
}

TEST(Quaternion, BadInputThrows) {
  EXPECT_THROW(Quaternion::from_axis_angle({0, 0, 0}, 1.0), std::invalid_argument);
  EXPECT_THROW(normalized(Quaternion{0, 0, 0, 0}), std::invalid_argument);
  try {
    Quaternion::from_axis_angle({0, 0, 0}, 1.0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axis must be a finite non-zero"), std::string::npos);
  }
}

}  // namespace
}  // namespace mushy
