#pragma once
// A rotation quaternion q = w + x i + y j + z k for the orientation of 3D grains. The
// orientation of a body maps body-frame vectors to the world: v_world = rotate(q, v_body).
// Composition follows the matrix product: rotate(p * q, v) = rotate(p, rotate(q, v)).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "support/vec3.h"

namespace mushy {

struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;

  constexpr Quaternion() = default;
  constexpr Quaternion(double w_, double x_, double y_, double z_) : w(w_), x(x_), y(y_), z(z_) {}

  constexpr bool operator==(const Quaternion&) const = default;
  constexpr Vec3 vec() const { return {x, y, z}; }

  // Rotation by `angle` (radians, right-handed) about `axis` (any non-zero length; throws
  // std::invalid_argument for a zero or non-finite axis).
  static Quaternion from_axis_angle(Vec3 axis, double angle) {
    const double len = norm(axis);
    if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(angle)) {
      std::ostringstream msg;
      msg << "Quaternion::from_axis_angle: the axis must be a finite non-zero vector and the "
             "angle finite (got axis ("
          << axis.x << ", " << axis.y << ", " << axis.z << "), angle " << angle << ")";
      throw std::invalid_argument(msg.str());
    }
    const double s = std::sin(0.5 * angle) / len;
    return {std::cos(0.5 * angle), s * axis.x, s * axis.y, s * axis.z};
  }

  // The shortest rotation taking the direction `from` onto `to` (both non-zero).
  static Quaternion from_to(Vec3 from, Vec3 to) {
    const Vec3 f = normalized(from), t = normalized(to);
    const double c = dot(f, t);
    if (c < -1.0 + 1e-12) return from_axis_angle(any_perpendicular(f), 3.14159265358979323846);
    // q = (1 + c, f × t) normalised: half the angle without trigonometry.
    const Vec3 v = cross(f, t);
    const double n = std::sqrt(2.0 * (1.0 + c));
    return {0.5 * n, v.x / n, v.y / n, v.z / n};
  }

  // From a proper rotation matrix (orthonormal, det +1), by Shepperd's method: the largest of
  // the four diagonal combinations is taken as the pivot, so no division by a small number.
  static Quaternion from_matrix(const Mat3& r) {
    const double t = r.m[0][0] + r.m[1][1] + r.m[2][2];
    Quaternion q;
    if (t >= r.m[0][0] && t >= r.m[1][1] && t >= r.m[2][2]) {
      const double s = 2.0 * std::sqrt(1.0 + t);
      q = {0.25 * s, (r.m[2][1] - r.m[1][2]) / s, (r.m[0][2] - r.m[2][0]) / s,
           (r.m[1][0] - r.m[0][1]) / s};
    } else if (r.m[0][0] >= r.m[1][1] && r.m[0][0] >= r.m[2][2]) {
      const double s = 2.0 * std::sqrt(1.0 + r.m[0][0] - r.m[1][1] - r.m[2][2]);
      q = {(r.m[2][1] - r.m[1][2]) / s, 0.25 * s, (r.m[0][1] + r.m[1][0]) / s,
           (r.m[0][2] + r.m[2][0]) / s};
    } else if (r.m[1][1] >= r.m[2][2]) {
      const double s = 2.0 * std::sqrt(1.0 + r.m[1][1] - r.m[0][0] - r.m[2][2]);
      q = {(r.m[0][2] - r.m[2][0]) / s, (r.m[0][1] + r.m[1][0]) / s, 0.25 * s,
           (r.m[1][2] + r.m[2][1]) / s};
    } else {
      const double s = 2.0 * std::sqrt(1.0 + r.m[2][2] - r.m[0][0] - r.m[1][1]);
      q = {(r.m[1][0] - r.m[0][1]) / s, (r.m[0][2] + r.m[2][0]) / s, (r.m[1][2] + r.m[2][1]) / s,
           0.25 * s};
    }
    return q.w < 0.0 ? Quaternion{-q.w, -q.x, -q.y, -q.z} : q;
  }

  // Rotation by the vector θ (angle |θ| about θ/|θ|); exact. Small angles (every DEM step)
  // take the series of cos(θ/2) and sin(θ/2)/θ, exact to round-off below θ = 1e-3 (the first
  // omitted terms are θ⁶/46080) and free of trigonometric calls.
  static Quaternion from_rotation_vector(Vec3 theta) {
    const double t2 = ::mushy::norm2(theta);
    if (t2 < 1e-6) {
      const double c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
      const double s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
      return {c, s * theta.x, s * theta.y, s * theta.z};
    }
    const double angle = std::sqrt(t2);
    const Vec3 axis = theta / angle;
    const double s = std::sin(0.5 * angle);
    return {std::cos(0.5 * angle), axis.x * s, axis.y * s, axis.z * s};
  }

  // Hamilton product.
  constexpr Quaternion operator*(const Quaternion& o) const {
    return {w * o.w - x * o.x - y * o.y - z * o.z, w * o.x + x * o.w + y * o.z - z * o.y,
            w * o.y - x * o.z + y * o.w + z * o.x, w * o.z + x * o.y - y * o.x + z * o.w};
  }
  constexpr Quaternion operator*(double s) const { return {w * s, x * s, y * s, z * s}; }
  constexpr Quaternion operator+(const Quaternion& o) const {
    return {w + o.w, x + o.x, y + o.y, z + o.z};
  }
};

constexpr Quaternion conjugate(const Quaternion& q) {
  return {q.w, -q.x, -q.y, -q.z};
}
constexpr double norm2(const Quaternion& q) {
  return q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
}
inline double norm(const Quaternion& q) {
  return std::sqrt(norm2(q));
}
// Unit quaternion in the same direction; throws std::invalid_argument for zero or non-finite q.
inline Quaternion normalized(const Quaternion& q) {
  const double n = norm(q);
  if (!(n > 0.0) || !std::isfinite(n)) {
    std::ostringstream msg;
    msg << "normalized(Quaternion): needs a finite non-zero quaternion (got (" << q.w << ", " << q.x
        << ", " << q.y << ", " << q.z << "))";
    throw std::invalid_argument(msg.str());
  }
  return q * (1.0 / n);
}

// The integrator's renormalisation after a step: no check, since the engine's own test for NaN
// names the grain and the step (normalized above is for input).
inline Quaternion renormalized(const Quaternion& q) {
  const double s = 1.0 / std::sqrt(norm2(q));
  return {q.w * s, q.x * s, q.y * s, q.z * s};
}

// q v q* for a unit q, as v + 2w (u × v) + 2 u × (u × v) with u = vec(q) (15 multiplies fewer
// than two Hamilton products).
constexpr Vec3 rotate(const Quaternion& q, Vec3 v) {
  const Vec3 u = q.vec();
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
// q* v q: world to body frame.
constexpr Vec3 rotate_inverse(const Quaternion& q, Vec3 v) {
  return rotate(conjugate(q), v);
}

// The rotation matrix of a unit q (columns = the body axes in the world).
constexpr Mat3 to_matrix(const Quaternion& q) {
  const double xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const double xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const double wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Mat3 r;
  r.m[0][0] = 1.0 - 2.0 * (yy + zz);
  r.m[0][1] = 2.0 * (xy - wz);
  r.m[0][2] = 2.0 * (xz + wy);
  r.m[1][0] = 2.0 * (xy + wz);
  r.m[1][1] = 1.0 - 2.0 * (xx + zz);
  r.m[1][2] = 2.0 * (yz - wx);
  r.m[2][0] = 2.0 * (xz - wy);
  r.m[2][1] = 2.0 * (yz + wx);
  r.m[2][2] = 1.0 - 2.0 * (xx + yy);
  return r;
}

// The body z axis in the world (the spheroid's symmetry axis): third column of to_matrix(q).
constexpr Vec3 body_z(const Quaternion& q) {
  return {2.0 * (q.x * q.z + q.w * q.y), 2.0 * (q.y * q.z - q.w * q.x),
          1.0 - 2.0 * (q.x * q.x + q.y * q.y)};
}

}  // namespace mushy
