#pragma once
// Sphere and spheroid grains and the cheap geometric primitives built on them: support function,
// shape matrix and its closed-form inverse, surface normals, the axis point of a normal, the
// closest surface point, projected extents. Everything here is allocation-free.
#include <algorithm>
#include <cmath>

#include "support/quaternion.h"
#include "support/vec3.h"

namespace mushy::dem {

struct Sphere {
  Vec3 centre;
  double radius = 1.0;
};

// Spheroid: semi-axis a along the symmetry axis (the body z axis, rotate(orientation, ez)),
// and two equal semi-axes b across it. Prolate a > b (aspect ratio α = a / b; the thesis's
// grains have α = 1.67, minor semi-axis r = b [4.1]), oblate a < b, a sphere a = b.
struct Spheroid {
  Vec3 centre;
  Quaternion orientation;  // unit; body frame -> world
  double a = 1.0;
  double b = 1.0;
};

// Throws std::invalid_argument unless all fields are finite, a > 0, b > 0 and |orientation|
// is 1 within 1e-6 (the engine keeps it normalised; a drifting quaternion is a bug upstream).
void check_spheroid(const Spheroid& s);
// Throws std::invalid_argument unless the centre is finite and radius > 0.
void check_sphere(const Sphere& s);

inline Vec3 axis(const Spheroid& s) {
  return body_z(s.orientation);
}

// Shape matrix M (xᵀ M x = 1 on the surface, x from the centre) and its inverse, both in
// closed form from the axis e: M = I/b² + (1/a² − 1/b²) e eᵀ, M⁻¹ = b² I + (a² − b²) e eᵀ.
inline Mat3 shape_matrix(const Spheroid& s) {
  const Vec3 e = axis(s);
  return Mat3::identity() * (1.0 / (s.b * s.b)) +
         outer(e, e) * (1.0 / (s.a * s.a) - 1.0 / (s.b * s.b));
}
inline Mat3 inverse_shape_matrix(const Spheroid& s) {
  const Vec3 e = axis(s);
  return Mat3::identity() * (s.b * s.b) + outer(e, e) * (s.a * s.a - s.b * s.b);
}

// h(u) = max_{x in s} (x − centre)·u = sqrt(uᵀ M⁻¹ u) = sqrt(b²|u|² + (a² − b²)(u·e)²).
// Homogeneous of degree 1 in u.
inline double support(const Spheroid& s, Vec3 u) {
  const double ue = dot(u, axis(s));
  return std::sqrt(s.b * s.b * norm2(u) + (s.a * s.a - s.b * s.b) * ue * ue);
}
inline double support(const Sphere& s, Vec3 u) {
  return s.radius * norm(u);
}

// The surface point whose outward normal is u (any non-zero length): centre + M⁻¹u / h(u).
inline Vec3 support_point(const Spheroid& s, Vec3 u) {
  const Vec3 e = axis(s);
  const double ue = dot(u, e);
  const double d = s.a * s.a - s.b * s.b;
  const double h = std::sqrt(s.b * s.b * norm2(u) + d * ue * ue);
  return s.centre + (s.b * s.b * u + (d * ue) * e) / h;
}

// Unit outward normal at a surface point x: ∝ M (x − centre) [4.16, 4.17].
inline Vec3 normal_at_point(const Spheroid& s, Vec3 x) {
  const Vec3 e = axis(s);
  const Vec3 l = x - s.centre;
  return normalized(l / (s.b * s.b) + (dot(l, e) * (1.0 / (s.a * s.a) - 1.0 / (s.b * s.b))) * e);
}

// Where the surface normal at x crosses the symmetry axis (the thesis's point B; for a sphere
// the centre): centre + (1 − b²/a²)(e·(x − centre)) e.
inline Vec3 axis_point(const Spheroid& s, Vec3 x) {
  const Vec3 e = axis(s);
  return s.centre + ((1.0 - (s.b * s.b) / (s.a * s.a)) * dot(x - s.centre, e)) * e;
}

// (x − centre)ᵀ M (x − centre): < 1 inside, 1 on the surface.
inline double shape_value(const Spheroid& s, Vec3 x) {
  const Vec3 l = x - s.centre;
  const double z = dot(l, axis(s));
  return (norm2(l) - z * z) / (s.b * s.b) + z * z / (s.a * s.a);
}
inline bool contains(const Spheroid& s, Vec3 x) {
  return shape_value(s, x) < 1.0;
}

// The surface point nearest to p (p inside or outside). By axial symmetry it lies in the
// meridian plane through p, where it is the nearest point of an ellipse, found by Newton on
// Eberly's Lagrange-multiplier equation (unique, bracketed root). Exact to rounding. For p on
// the axis inside the spheroid the answer is a circle; one point of it is returned.
Vec3 closest_surface_point(const Spheroid& s, Vec3 p);

// Signed distance from p to the surface: > 0 outside, < 0 inside.
double signed_distance(const Spheroid& s, Vec3 p);

// Radius of the circumscribed sphere (broad phase).
inline double bounding_radius(const Spheroid& s) {
  return std::max(s.a, s.b);
}
inline bool bounding_spheres_overlap(const Spheroid& i, const Spheroid& j) {
  const double r = bounding_radius(i) + bounding_radius(j);
  return norm2(j.centre - i.centre) < r * r;
}

// Smallest radius of curvature anywhere on the surface: min(a,b)² / max(a,b) (b²/a at the tips
// of a prolate spheroid).
inline double min_curvature_radius(const Spheroid& s) {
  const double lo = std::min(s.a, s.b), hi = std::max(s.a, s.b);
  return lo * lo / hi;
}

inline double volume(const Spheroid& s) {
  return 4.0 / 3.0 * 3.14159265358979323846 * s.a * s.b * s.b;
}

// Semi-axes of the shadow of s on a plane perpendicular to the unit direction dir (an
// ellipse): b across both, and sqrt(a² sin²θ + b² cos²θ), θ the angle between axis and dir.
struct Shadow {
  double semi_axis_1;  // sqrt(a² sin²θ + b² cos²θ), in the plane of axis and dir
  double semi_axis_2;  // b
};
inline Shadow projected_semi_axes(const Spheroid& s, Vec3 dir) {
  const double c = dot(axis(s), dir);
  const double sin2 = std::max(0.0, 1.0 - c * c);
  return {std::sqrt(s.a * s.a * sin2 + s.b * s.b * c * c), s.b};
}
// ℓ of the drag law [4.24]: the largest extent of s perpendicular to the motion `dir` (unit),
// i.e. the shadow's major axis; 2r for a sphere of radius r.
inline double projected_length(const Spheroid& s, Vec3 dir) {
  const Shadow sh = projected_semi_axes(s, dir);
  return 2.0 * std::max(sh.semi_axis_1, sh.semi_axis_2);
}
// Width of s along the unit direction u: 2 h(u).
inline double width_along(const Spheroid& s, Vec3 u) {
  return 2.0 * support(s, u);
}

}  // namespace mushy::dem
