#include "dem_service/shapes/2d/ellipse.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mushy::dem {

void check_ellipse(const Ellipse& e) {
  const bool finite = std::isfinite(e.centre.x) && std::isfinite(e.centre.y) &&
                      std::isfinite(e.angle) && std::isfinite(e.a) && std::isfinite(e.b);
  if (!finite || !(e.b > 0.0) || !(e.a >= e.b)) {
    std::ostringstream msg;
    msg << "Ellipse: semi-axes must be finite with a >= b > 0 (got a = " << e.a << ", b = " << e.b
        << ", angle = " << e.angle << ")";
    throw std::invalid_argument(msg.str());
  }
}

namespace {

// Root of G(s) = (r0 z0 / (s + r0))² + (z1 / (s + 1))² - 1 by bisection until the bracket
// cannot shrink further (Eberly). z0, z1 > 0, r0 = (a/b)² >= 1, g = G(0).
double eberly_root(double r0, double z0, double z1, double g) {
  const double n0 = r0 * z0;
  double s0 = z1 - 1.0;
  double s1 = g < 0.0 ? 0.0 : std::hypot(n0, z1) - 1.0;
  double s = 0.0;
  for (int it = 0; it < 1100; ++it) {
    s = 0.5 * (s0 + s1);
    if (s == s0 || s == s1) break;
    const double ratio0 = n0 / (s + r0);
    const double ratio1 = z1 / (s + 1.0);
    const double gs = ratio0 * ratio0 + ratio1 * ratio1 - 1.0;
    if (gs > 0.0) {
      s0 = s;
    } else if (gs < 0.0) {
      s1 = s;
    } else {
      break;
    }
  }
  return s;
}

}  // namespace

Vec2 closest_boundary_point(const Ellipse& e, Vec2 p) {
  const Vec2 e1 = major_axis(e);
  const Vec2 l = to_local(e1, p - e.centre);
  // Work in the first quadrant and restore the signs at the end.
  const double y0 = std::abs(l.x), y1 = std::abs(l.y);
  const double e0 = e.a, f1 = e.b;
  double x0 = 0.0, x1 = 0.0;
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = y0 / e0, z1 = y1 / f1;
      const double g = z0 * z0 + z1 * z1 - 1.0;
      if (g != 0.0) {
        const double r0 = (e0 / f1) * (e0 / f1);
        const double s = eberly_root(r0, z0, z1, g);
        x0 = r0 * y0 / (s + r0);
        // Near the major axis s + 1 underflows; take x1 from the ellipse equation instead.
        const double x1_direct = y1 / (s + 1.0);
        x1 = (s + 1.0 > 0.0 && x1_direct <= f1)
                 ? x1_direct
                 : f1 * std::sqrt(std::max(0.0, 1.0 - (x0 / e0) * (x0 / e0)));
      } else {
        x0 = y0;
        x1 = y1;
      }
    } else {
      x0 = 0.0;
      x1 = f1;
    }
  } else {
    const double numer0 = e0 * y0, denom0 = e0 * e0 - f1 * f1;
    if (numer0 < denom0) {
      const double xde0 = numer0 / denom0;
      x0 = e0 * xde0;
      x1 = f1 * std::sqrt(1.0 - xde0 * xde0);
    } else {
      x0 = e0;
      x1 = 0.0;
    }
  }
  return e.centre + from_local(e1, Vec2{std::copysign(x0, l.x), std::copysign(x1, l.y)});
}

}  // namespace mushy::dem
