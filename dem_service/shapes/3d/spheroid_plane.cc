#include "dem_service/shapes/3d/spheroid_plane.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dem_service/shapes/unit_normal.h"

namespace mushy::dem {

Contact3D contact_spheroid_plane(const Spheroid& s, Vec3 point_on_plane, Vec3 inward_normal) {
  const Vec3 n = internal::unit_wall_normal(inward_normal, "contact_spheroid_plane");
  const Vec3 x = support_point(s, -n);
  Contact3D c;
  c.normal = n;
  c.overlap = dot(point_on_plane - x, n);  // = h(−n) − (c − p)·n
  c.touching = c.overlap > 0.0;
  c.point = x + (0.5 * c.overlap) * n;
  return c;
}

ThesisPlaneContact thesis_plane_contact(double alpha, double r, double a, double b, double c,
                                        double d) {
  if (!(alpha > 0.0) || !(r > 0.0) || !(a * a + b * b + c * c > 0.0) || !std::isfinite(d)) {
    std::ostringstream msg;
    msg << "thesis_plane_contact: needs alpha > 0, r > 0, a non-zero plane normal (a, b, c) and "
           "a finite d (got alpha = "
        << alpha << ", r = " << r << ", (" << a << ", " << b << ", " << c << "), d = " << d << ")";
    throw std::invalid_argument(msg.str());
  }
  if (c < 0.0) {
    a = -a;
    b = -b;
    c = -c;
    d = -d;
  }
  // [4.2–4.8]
  const double side = (c > 0.0 ? -d / c : -d) >= 0.0 ? 1.0 : -1.0;
  const double k = side * std::sqrt(a * a + b * b + alpha * alpha * c * c) / r;
  ThesisPlaneContact out;
  out.A = {a / k, b / k, alpha * alpha * c / k};
  out.B = {0.0, 0.0, (alpha * alpha - 1.0) * c / k};
  const double t = -(c * out.B.z + d) / (a * a + b * b + c * c);
  out.C = {a * t, b * t, c * t + out.B.z};
  out.overlap = norm(out.A - out.B) - norm(out.C - out.B);
  out.normal = normalized(Vec3{-out.A.x, -out.A.y, -out.A.z / (alpha * alpha)});  // [4.16, 4.17]
  return out;
}

}  // namespace mushy::dem
