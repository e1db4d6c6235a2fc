#pragma once
// An ellipse grain and the cheap geometric primitives built on it: support function, frame
// changes, points and normals at an eccentric anomaly θ. Everything here is allocation-free.
#include <cmath>

#include "support/vec2.h"

namespace mushy::dem {

// a >= b > 0; the major axis lies along (cos angle, sin angle). Aspect ratio α = a / b and
// the minor semi-axis is the thesis's r (models.md section 3).
struct Ellipse {
  Vec2 centre;
  double angle = 0.0;
  double a = 1.0;
  double b = 1.0;
};

// Throws std::invalid_argument unless a >= b > 0 and all fields are finite.
void check_ellipse(const Ellipse& e);

inline Vec2 major_axis(const Ellipse& e) {
  return {std::cos(e.angle), std::sin(e.angle)};
}

// World vector -> components in the ellipse frame (e1 = major axis, e2 = perp(e1)).
inline Vec2 to_local(Vec2 e1, Vec2 v) {
  return {dot(v, e1), dot(v, perp(e1))};
}
inline Vec2 from_local(Vec2 e1, Vec2 l) {
  return l.x * e1 + l.y * perp(e1);
}

// h(u) = max_{x in e} (x - centre)·u = sqrt(a²(u·e1)² + b²(u·e2)²). Homogeneous of degree 1
// in u, so a non-unit u scales the result.
inline double support(const Ellipse& e, Vec2 u) {
  const Vec2 l = to_local(major_axis(e), u);
  return std::sqrt(e.a * e.a * l.x * l.x + e.b * e.b * l.y * l.y);
}

// The boundary point whose outward normal is u (any non-zero length).
inline Vec2 support_point(const Ellipse& e, Vec2 u) {
  const Vec2 e1 = major_axis(e);
  const Vec2 l = to_local(e1, u);
  const double h = std::sqrt(e.a * e.a * l.x * l.x + e.b * e.b * l.y * l.y);
  return e.centre + from_local(e1, Vec2{e.a * e.a * l.x, e.b * e.b * l.y} / h);
}

// Width of e perpendicular to the unit direction dir: L_3 of the drag law [2.6].
inline double projected_length(const Ellipse& e, Vec2 dir) {
  return 2.0 * support(e, perp(dir));
}

// Broad phase: the circumscribed circles overlap, |c_i - c_j| < a_i + a_j.
inline bool bounding_circles_overlap(const Ellipse& i, const Ellipse& j) {
  const double s = i.a + j.a;
  return norm2(j.centre - i.centre) < s * s;
}

// Boundary point at eccentric anomaly θ: centre + a cosθ e1 + b sinθ e2.
inline Vec2 point_at(const Ellipse& e, double theta) {
  return e.centre + from_local(major_axis(e), Vec2{e.a * std::cos(theta), e.b * std::sin(theta)});
}

// Unit outward normal at eccentric anomaly θ: ∝ (b cosθ, a sinθ) in the ellipse frame.
inline Vec2 normal_at(const Ellipse& e, double theta) {
  return normalized(from_local(major_axis(e), Vec2{e.b * std::cos(theta), e.a * std::sin(theta)}));
}

// Unit outward normal at a boundary point x: ∝ A (x - centre), A = R diag(1/a², 1/b²) Rᵀ.
inline Vec2 normal_at_point(const Ellipse& e, Vec2 x) {
  const Vec2 e1 = major_axis(e);
  const Vec2 l = to_local(e1, x - e.centre);
  return normalized(from_local(e1, Vec2{l.x / (e.a * e.a), l.y / (e.b * e.b)}));
}

// Eccentric anomaly of the boundary point whose outward normal is u.
inline double theta_facing(const Ellipse& e, Vec2 u) {
  const Vec2 l = to_local(major_axis(e), u);
  return std::atan2(e.b * l.y, e.a * l.x);
}

// Closest boundary point of e to p, for p inside or outside (Eberly's robust bisection,
// "Distance from a point to an ellipse", Geometric Tools 2013). Not for the hot pair loop.
Vec2 closest_boundary_point(const Ellipse& e, Vec2 p);

// True when p lies strictly inside e.
inline bool contains(const Ellipse& e, Vec2 p) {
  const Vec2 l = to_local(major_axis(e), p - e.centre);
  return (l.x * l.x) / (e.a * e.a) + (l.y * l.y) / (e.b * e.b) < 1.0;
}

}  // namespace mushy::dem
