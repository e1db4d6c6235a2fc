#pragma once
// Internal to shapes/3d/: a spheroid with its axis unpacked from the quaternion once, so the
// iterative methods do not rebuild it at every use, and the nearest-point solver with a warm
// start. Formulas as in spheroid.h.
#include <cmath>

#include "dem_service/shapes/3d/spheroid.h"

namespace mushy::dem::internal {

struct Body {
  Vec3 c, e;            // centre, unit symmetry axis
  double a, b, a2, b2;  // semi-axes and their squares
  double d;             // a² − b²
  double kappa;         // 1 − b²/a²: axis point of x is c + kappa (e·(x − c)) e

  explicit Body(const Spheroid& s)
      : c(s.centre),
        e(axis(s)),
        a(s.a),
        b(s.b),
        a2(s.a * s.a),
        b2(s.b * s.b),
        d(a2 - b2),
        kappa(1.0 - b2 / a2) {}

  double support(Vec3 u) const {
    const double ue = dot(u, e);
    return std::sqrt(b2 * norm2(u) + d * ue * ue);
  }
  Vec3 inverse_shape(Vec3 u) const { return b2 * u + (d * dot(u, e)) * e; }
  Vec3 support_point(Vec3 u) const {
    const Vec3 m = inverse_shape(u);
    return c + m / std::sqrt(dot(u, m));
  }
  Vec3 normal_at(Vec3 x) const {
    const Vec3 l = x - c;
    return normalized(l / b2 + (dot(l, e) * (1.0 / a2 - 1.0 / b2)) * e);
  }
  Vec3 axis_point(Vec3 x) const { return c + (kappa * dot(x - c, e)) * e; }
};

// Nearest surface point of the ellipse (x0/e0)² + (x1/e1)² = 1 to (y0, y1), y0, y1 >= 0, in
// the first quadrant (Eberly, "Distance from a point to an ellipse, an ellipsoid, or a
// hyperellipsoid", Geometric Tools 2013): x_k = e_k² y_k / (t + e_k²), t the root of
// F(t) = Σ (e_k y_k / (t + e_k²))² − 1 on t > −min(e_k)², where F is convex and decreasing, so
// the root is unique and bracketed; safeguarded Newton from *t (NaN or outside the bracket:
// from 0, the root for a point on the surface). *t out: the root.
void nearest_in_quadrant(double e0, double e1, double y0, double y1, double* t, double* x0,
                         double* x1);

// Nearest surface point of body to p, warm-started from *t (NaN = none; out: the root). For p
// on the axis the meridian plane is any_perpendicular(e).
Vec3 nearest_point(const Body& body, Vec3 p, double* t);

}  // namespace mushy::dem::internal
