#pragma once
// The small 3D vector and unit-quaternion math the 3D engine needs, kept inside engine3d/ so the
// engine builds independently of support/vec3.h and support/quaternion.h (to be unified later:
// the names and operators follow support/vec2.h so a `using` can replace them).
#include <cmath>

namespace mushy::dem3d {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;

  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}

  constexpr bool operator==(const Vec3&) const = default;
  constexpr Vec3 operator+(Vec3 o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(Vec3 o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
  constexpr Vec3& operator+=(Vec3 o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(Vec3 o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};

constexpr Vec3 operator*(double s, Vec3 v) {
  return {s * v.x, s * v.y, s * v.z};
}
constexpr double dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
constexpr double norm2(Vec3 a) {
  return dot(a, a);
}
inline double norm(Vec3 a) {
  return std::sqrt(norm2(a));
}
inline Vec3 normalized(Vec3 a) {
  const double n = norm(a);
  return n > 0.0 ? a / n : Vec3{};
}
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

}  // namespace mushy::dem3d
