#pragma once
// The 3D math of the engine: support/vec3.h's Vec3, and the unit quaternion Quat with the member
// operations the integrator uses (support/quaternion.h's Quaternion has the same layout and
// convention, body → space; the shape kernels convert with to_quaternion()).
#include <cmath>

#include "support/quaternion.h"
#include "support/vec3.h"

namespace mushy::dem3d {

// The vector type is support/vec3.h's, so the engine hands its vectors to the contact geometry
// (shapes/3d/) without conversion; the free functions come along for unqualified use here.
using Vec3 = ::mushy::Vec3;
using ::mushy::cross;
using ::mushy::dot;
using ::mushy::norm;
using ::mushy::norm2;
using ::mushy::normalized;

// Component-wise product (principal inertia times a body-frame vector).
constexpr Vec3 hadamard(Vec3 a, Vec3 b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}

// Unit quaternion w + xi + yj + zk for a rotation body → space: v_space = q v_body q*.
struct Quat {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;

  constexpr bool operator==(const Quat&) const = default;
  constexpr Quat operator*(const Quat& o) const {  // Hamilton product
    return {w * o.w - x * o.x - y * o.y - z * o.z, w * o.x + x * o.w + y * o.z - z * o.y,
            w * o.y - x * o.z + y * o.w + z * o.x, w * o.z + x * o.y - y * o.x + z * o.w};
  }
  constexpr Quat conjugate() const { return {w, -x, -y, -z}; }
  constexpr double norm2() const { return w * w + x * x + y * y + z * z; }
  Quat normalized() const {
    const double s = 1.0 / std::sqrt(norm2());
    return {w * s, x * s, y * s, z * s};
  }
  // Body → space.
  constexpr Vec3 rotate(Vec3 v) const {
    const Vec3 u{x, y, z};
    const Vec3 t = 2.0 * cross(u, v);
    return v + w * t + cross(u, t);
  }
  // Space → body.
  constexpr Vec3 rotate_inverse(Vec3 v) const { return conjugate().rotate(v); }
  // The body z axis (the spheroid's symmetry axis) in the space frame: R's third column.
  constexpr Vec3 axis_z() const {
    return {2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)};
  }

  // Rotation by `angle` about the unit vector `axis`.
  static Quat from_axis_angle(Vec3 axis, double angle) {
    const double s = std::sin(0.5 * angle);
    return {std::cos(0.5 * angle), axis.x * s, axis.y * s, axis.z * s};
  }
  // Rotation by the vector θ (angle |θ| about θ/|θ|); exact. Small angles (every DEM step)
  // take the series of cos(θ/2) and sin(θ/2)/θ, exact to round-off below θ = 1e-3 (the first
  // omitted terms are θ⁶/46080) and free of trigonometric calls.
  static Quat from_rotation_vector(Vec3 theta) {
    const double t2 = ::mushy::dem3d::norm2(theta);
    if (t2 < 1e-6) {
      const double c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
      const double s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
      return {c, s * theta.x, s * theta.y, s * theta.z};
    }
    const double angle = std::sqrt(t2);
    return from_axis_angle(theta / angle, angle);
  }
};

inline ::mushy::Quaternion to_quaternion(const Quat& q) {
  return {q.w, q.x, q.y, q.z};
}

}  // namespace mushy::dem3d
