#include "dem_service/shapes/3d/frustum.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "dem_service/shapes/3d/internal/body.h"
#include "dem_service/shapes/contact_records.h"

namespace mushy::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

// Azimuth of x about the z axis (0 on the axis).
double azimuth(Vec3 x) {
  return (x.x == 0.0 && x.y == 0.0) ? 0.0 : std::atan2(x.y, x.x);
}

Vec2 meridian_point(Vec3 x) {
  return {std::sqrt(x.x * x.x + x.y * x.y), x.z};
}

// Unit radial direction of x (fallback on the axis).
Vec3 radial_of(Vec3 x, Vec3 fallback) {
  const double rho = std::sqrt(x.x * x.x + x.y * x.y);
  return rho > 0.0 ? Vec3{x.x / rho, x.y / rho, 0.0} : fallback;
}

// Parameter of the meridian point m projected on p0 + t (p1 − p0).
double segment_parameter(const FrustumSegment& f, Vec2 m) {
  const Vec2 d = f.p1 - f.p0;
  return dot(m - f.p0, d) / norm2(d);
}

}  // namespace

FrustumSegment make_frustum(Vec2 p0, Vec2 p1, Vec2 inward) {
  const Vec2 d = p1 - p0;
  const double len = norm(d), nlen = norm(inward);
  const bool ok = finite(p0) && finite(p1) && finite(inward) && p0.x >= 0.0 && p1.x >= 0.0 &&
                  len > 0.0 && nlen > 0.0 && std::abs(dot(d, inward)) <= 1e-6 * len * nlen;
  if (!ok) {
    std::ostringstream msg;
    msg << "make_frustum: needs finite distinct meridian points (r, z) with r >= 0 and a non-zero "
           "inward normal perpendicular to p1 - p0 (got p0 = ("
        << p0.x << ", " << p0.y << "), p1 = (" << p1.x << ", " << p1.y << "), inward = ("
        << inward.x << ", " << inward.y << "))";
    throw std::invalid_argument(msg.str());
  }
  return {p0, p1, inward / nlen};
}

RingEdge make_ring(double r, double z) {
  if (!(r >= 0.0) || !std::isfinite(r) || !std::isfinite(z)) {
    std::ostringstream msg;
    msg << "make_ring: needs a finite radius r >= 0 and a finite height z (got r = " << r
        << ", z = " << z << ")";
    throw std::invalid_argument(msg.str());
  }
  return {r, z};
}

Contact3D contact_frustum(const Sphere& s, const FrustumSegment& f) {
  const Vec2 m = meridian_point(s.centre);
  const double t = segment_parameter(f, m);
  if (t < 0.0 || t > 1.0) return Contact3D{};
  const Vec3 n = f.inward.x * radial_of(s.centre, {1.0, 0.0, 0.0}) + Vec3{0.0, 0.0, f.inward.y};
  Contact3D c;
  c.normal = n;
  c.overlap = s.radius - dot(m - f.p0, f.inward);
  c.touching = c.overlap > 0.0;
  c.point = s.centre - (s.radius - 0.5 * c.overlap) * n;
  return c;
}

Contact3D contact_ring(const Sphere& s, const RingEdge& ring) {
  const double psi = azimuth(s.centre);
  const Vec3 q{ring.r * std::cos(psi), ring.r * std::sin(psi), ring.z};
  return internal::ball_point<Contact3D>(s.centre, s.radius, q, Vec3{0.0, 0.0, 1.0});
}

Contact3D contact_frustum(const Spheroid& sp, const FrustumSegment& f, const GeometryOptions& opt) {
  const internal::Body body(sp);
  // The azimuth is carried as the unit radial vector (no trigonometry in the loop).
  Vec3 u = radial_of(sp.centre, {1.0, 0.0, 0.0});
  Vec3 n = f.inward.x * u + Vec3{0.0, 0.0, f.inward.y};
  Vec3 x = body.support_point(-n);
  bool ok = false;
  int it = 0;
  while (it < opt.max_iterations) {
    ++it;
    const Vec3 next = radial_of(x, u);
    const double step = norm(cross(next, u));  // |sin Δψ|
    const bool same_side = dot(next, u) > 0.0;
    u = next;
    n = f.inward.x * u + Vec3{0.0, 0.0, f.inward.y};
    x = body.support_point(-n);
    if (same_side && step < opt.tolerance) {
      ok = true;
      break;
    }
  }
  const Vec2 m{dot(x, u), x.z};  // x lies in the meridian half-plane of u (to the tolerance)
  const double t = segment_parameter(f, m);
  if (t < 0.0 || t > 1.0) {
    Contact3D empty;
    empty.converged = ok;
    empty.iterations = it;
    return empty;
  }
  Contact3D c;
  c.normal = n;
  c.overlap = -dot(m - f.p0, f.inward);
  c.touching = c.overlap > 0.0;
  c.point = x + (0.5 * c.overlap) * n;
  c.converged = ok;
  c.iterations = it;
  return c;
}

Contact3D contact_ring(const Spheroid& sp, const RingEdge& ring, const GeometryOptions& opt) {
  const internal::Body body(sp);
  const double phi = azimuth(sp.centre);
  const Vec2 mc = meridian_point(sp.centre);
  // Arc of the ring inside the bounding sphere: |ψ − φ| <= w.
  const double rb = bounding_radius(sp);
  const double dz = ring.z - mc.y;
  const double denom = 2.0 * mc.x * ring.r;
  double w = kPi;
  if (denom > 0.0) {
    const double cw = (mc.x * mc.x + ring.r * ring.r + dz * dz - rb * rb) / denom;
    w = cw >= 1.0 ? 0.0 : (cw <= -1.0 ? kPi : std::acos(cw));
  } else {
    w = 0.0;  // centre on the axis or a ring of radius 0: all ring points are equally far
  }
  auto ring_point = [&](double psi) {
    return Vec3{ring.r * std::cos(psi), ring.r * std::sin(psi), ring.z};
  };
  // Depth of q inside the spheroid (−signed distance).
  auto depth = [&](double psi, Vec3* nearest) {
    const Vec3 q = ring_point(psi);
    double t = std::numeric_limits<double>::quiet_NaN();
    *nearest = internal::nearest_point(body, q, &t);
    const double d = norm(q - *nearest);
    return shape_value(sp, q) < 1.0 ? d : -d;
  };
  Vec3 xs;
  double best_psi = phi, best = depth(phi, &xs);
  int it = 1;
  bool ok = true;
  if (w > 0.0) {
    constexpr int kScan = 16;
    const double h = 2.0 * w / kScan;
    for (int k = 0; k <= kScan; ++k) {
      const double psi = phi - w + k * h;
      const double v = depth(psi, &xs);
      ++it;
      if (v > best) {
        best = v;
        best_psi = psi;
      }
    }
    // Golden section on [best − h, best + h].
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = best_psi - h, hi = best_psi + h;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = depth(x1, &xs), f2 = depth(x2, &xs);
    it += 2;
    ok = false;
    for (int k = 0; k < 200; ++k) {
      if (hi - lo < opt.tolerance) {
        ok = true;
        break;
      }
      if (f1 > f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - g * (hi - lo);
        f1 = depth(x1, &xs);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + g * (hi - lo);
        f2 = depth(x2, &xs);
      }
      ++it;
    }
    const double mid = 0.5 * (lo + hi);
    const double fm = depth(mid, &xs);
    if (fm >= best) {
      best = fm;
      best_psi = mid;
    }
  }
  Vec3 x;
  best = depth(best_psi, &x);
  const Vec3 q = ring_point(best_psi);
  Contact3D c;
  c.normal = -body.normal_at(x);
  c.overlap = best;
  c.touching = best > 0.0;
  c.point = 0.5 * (q + x);
  c.converged = ok;
  c.iterations = it;
  return c;
}

}  // namespace mushy::dem
