#pragma once
// Independent references for the geometry tests: brute-force sampling, never the code under
// test (only the support function, itself checked against sampling in support_test.cc).
#include <algorithm>
#include <cmath>
#include <vector>

#include "dem_service/shapes/2d/ellipse.h"

namespace mushy::dem::testing {

constexpr double kPi = 3.14159265358979323846;

inline Vec2 unit(double t) {
  return {std::cos(t), std::sin(t)};
}

// Separation of the pair along the unit normal n(ψ): D = r·n − h_i(n) − h_j(−n). Its maximum
// over ψ is minus the minimum-translation overlap (the physical common normal, where
// dD/dψ = (X_j − X_i)·t = 0).
inline double separation(const Ellipse& i, const Ellipse& j, double psi) {
  const Vec2 n = unit(psi);
  return dot(j.centre - i.centre, n) - support(i, n) - support(j, -n);
}

struct ReferenceContact {
  double overlap;  // −max D
  double psi;      // argmax
};

// Dense sampling of D then golden-section refinement around the best sample.
inline ReferenceContact reference_contact(const Ellipse& i, const Ellipse& j, int samples = 4000) {
  double best_psi = 0.0, best = -1e300;
  for (int k = 0; k < samples; ++k) {
    const double psi = 2.0 * kPi * k / samples;
    const double v = separation(i, j, psi);
    if (v > best) {
      best = v;
      best_psi = psi;
    }
  }
  const double h = 2.0 * kPi / samples;
  double lo = best_psi - h, hi = best_psi + h;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 100; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (separation(i, j, m1) > separation(i, j, m2)) {
      hi = m2;
    } else {
      lo = m1;
    }
  }
  const double psi = 0.5 * (lo + hi);
  return {-separation(i, j, psi), psi};
}

// Inscribed polygon of e with n vertices at equal steps of the eccentric anomaly.
inline std::vector<Vec2> polygon(const Ellipse& e, int n) {
  std::vector<Vec2> p(n);
  for (int k = 0; k < n; ++k) p[k] = point_at(e, 2.0 * kPi * k / n);
  return p;
}

// Is x strictly inside the inscribed polygon of e (n vertices)? The affine map to the unit circle
// keeps the fan from the centre, so the edge to test follows from x's angle there: O(1).
inline bool inside_polygon(const Ellipse& e, int n, Vec2 x) {
  const Vec2 l = to_local(major_axis(e), x - e.centre);
  const Vec2 u{l.x / e.a, l.y / e.b};
  double phi = std::atan2(u.y, u.x);
  if (phi < 0.0) phi += 2.0 * kPi;
  const int k = std::min(n - 1, static_cast<int>(phi / (2.0 * kPi / n)));
  const Vec2 v0 = unit(2.0 * kPi * k / n), v1 = unit(2.0 * kPi * (k + 1) / n);
  return cross(v1 - v0, u - v0) > 0.0;
}

// Do the inscribed polygons intersect? Vertex containment both ways: for nearly touching convex
// shapes sampled this densely, the first contact is always a vertex inside the other polygon.
inline bool polygons_intersect(const Ellipse& i, const Ellipse& j, int n) {
  for (const Vec2& x : polygon(i, n)) {
    if (inside_polygon(j, n, x)) return true;
  }
  for (const Vec2& x : polygon(j, n)) {
    if (inside_polygon(i, n, x)) return true;
  }
  return false;
}

// Distance along u (from i's centre) at which j, centred at c_i + d u, just touches i:
// bisection on the polygon test.
inline double touching_distance(Ellipse i, Ellipse j, Vec2 u, int n = 8192) {
  double lo = 0.0, hi = i.a + j.a + 1e-9;  // lo: overlapping, hi: apart
  for (int it = 0; it < 50; ++it) {
    const double mid = 0.5 * (lo + hi);
    j.centre = i.centre + mid * u;
    if (polygons_intersect(i, j, n)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace mushy::dem::testing
