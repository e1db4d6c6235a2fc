#include "dem_service/shapes/3d/spheroid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dem_service/shapes/3d/internal/body.h"

namespace mushy::dem {

void check_spheroid(const Spheroid& s) {
  const Quaternion& q = s.orientation;
  const bool finite = std::isfinite(s.centre.x) && std::isfinite(s.centre.y) &&
                      std::isfinite(s.centre.z) && std::isfinite(s.a) && std::isfinite(s.b) &&
                      std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) &&
                      std::isfinite(q.z);
  if (!finite || !(s.a > 0.0) || !(s.b > 0.0) || !(std::abs(norm(q) - 1.0) <= 1e-6)) {
    std::ostringstream msg;
    msg << "Spheroid: needs finite fields, semi-axes a > 0 and b > 0, and a unit orientation "
           "quaternion (|q| = 1 within 1e-6); got a = "
        << s.a << ", b = " << s.b << ", |q| = " << norm(q);
    throw std::invalid_argument(msg.str());
  }
}

void check_sphere(const Sphere& s) {
  const bool finite =
      std::isfinite(s.centre.x) && std::isfinite(s.centre.y) && std::isfinite(s.centre.z);
  if (!finite || !(s.radius > 0.0) || !std::isfinite(s.radius)) {
    std::ostringstream msg;
    msg << "Sphere: needs a finite centre and a finite radius > 0 (got radius " << s.radius << ")";
    throw std::invalid_argument(msg.str());
  }
}

namespace internal {

void nearest_in_quadrant(double e0, double e1, double y0, double y1, double* t, double* x0,
                         double* x1) {
  // Order so that E >= e: Y is the coordinate along E, y along e.
  const bool swap = e0 < e1;
  const double E = swap ? e1 : e0, e = swap ? e0 : e1;
  const double Y = swap ? y1 : y0, y = swap ? y0 : y1;
  const double E2 = E * E, e2 = e * e;
  double X = 0.0, x = 0.0, root = 0.0;
  if (y > 0.0) {
    if (Y > 0.0) {
      const double EY = E * Y, ey = e * y;
      double lo = -e2 + ey, hi = -e2 + std::sqrt(EY * EY + ey * ey);
      double s = (std::isfinite(*t) && *t > lo && *t < hi) ? *t : std::clamp(0.0, lo, hi);
      for (int it = 0; it < 100; ++it) {
        const double u0 = EY / (s + E2), u1 = ey / (s + e2);
        const double f = u0 * u0 + u1 * u1 - 1.0;
        if (f > 0.0) {
          lo = s;
        } else if (f < 0.0) {
          hi = s;
        } else {
          break;
        }
        const double df = -2.0 * (u0 * u0 / (s + E2) + u1 * u1 / (s + e2));
        double next = s - f / df;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        const bool done = std::abs(next - s) <= 4e-16 * (std::abs(s) + e2);
        s = next;
        if (done || hi - lo <= 4e-16 * (std::abs(s) + e2)) break;
      }
      root = s;
      X = E2 * Y / (s + E2);
      x = e2 * y / (s + e2);
    } else {
      X = 0.0;
      x = e;
      root = e * y - e2;
    }
  } else if (E2 > e2 && Y * E < E2 - e2) {
    // On the major axis inside the evolute's cusp: the nearest point is off the axis.
    X = E2 * Y / (E2 - e2);
    x = e * std::sqrt(std::max(0.0, 1.0 - (X / E) * (X / E)));
    root = -e2;
  } else {
    X = E;
    x = 0.0;
    root = E * Y - E2;
  }
  *t = root;
  *x0 = swap ? x : X;
  *x1 = swap ? X : x;
}

Vec3 nearest_point(const Body& body, Vec3 p, double* t) {
  const Vec3 l = p - body.c;
  const double z = dot(l, body.e);
  const Vec3 w = l - z * body.e;
  const double rho = norm(w);
  const Vec3 radial = rho > 0.0 ? w / rho : any_perpendicular(body.e);
  double x_ax = 0.0, x_rad = 0.0;
  nearest_in_quadrant(body.a, body.b, std::abs(z), rho, t, &x_ax, &x_rad);
  return body.c + std::copysign(x_ax, z) * body.e + x_rad * radial;
}

}  // namespace internal

Vec3 closest_surface_point(const Spheroid& s, Vec3 p) {
  double t = std::numeric_limits<double>::quiet_NaN();
  return internal::nearest_point(internal::Body(s), p, &t);
}

double signed_distance(const Spheroid& s, Vec3 p) {
  const double d = norm(p - closest_surface_point(s, p));
  return contains(s, p) ? -d : d;
}

}  // namespace mushy::dem
