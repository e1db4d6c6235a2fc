#pragma once
// Bridges the structure-of-arrays state to the shape geometry (shapes/): one small kernel type
// per grain shape, each with the same static members, chosen once per run (static dispatch).
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string_view>

#include "dem_service/common/geometry_counters.h"
#include "dem_service/particles/particles.h"
#include "dem_service/shapes/2d/disc_contact.h"
#include "dem_service/shapes/2d/ellipse.h"
#include "dem_service/shapes/2d/ellipse_contact.h"
#include "dem_service/shapes/2d/ellipse_wall.h"

namespace mushy::dem {

enum class PairMethod { kCommonNormal, kPerramWertheim };

struct EllipseKernel {
  static constexpr std::string_view name = "ellipse";
  static Ellipse body(const Particles& p, std::size_t i) {
    return {{p.x[i], p.y[i]}, p.angle[i], p.a[i], p.b[i]};
  }
  static double area(double a, double b) { return std::numbers::pi * a * b; }
  static double inertia(double mass, double a, double b) { return mass * (a * a + b * b) / 4.0; }

  static Contact2D pair(const Particles& p, std::size_t i, std::size_t j, PairMethod method,
                        const GeometryOptions& opt, double* warm, GeometryCounters& count) {
    const Ellipse ei = body(p, i), ej = body(p, j);
    ++count.evaluations;
    // Separating-axis test along the line of centres: a positive gap there proves the pair
    // apart, cheaply, for most listed pairs that are near but not touching.
    const Vec2 r = ej.centre - ei.centre;
    const double d = norm(r);
    if (d > 0.0) {
      const Vec2 u = r / d;
      const double gap = d - support(ei, u) - support(ej, -u);
      if (gap > 0.0) {
        Contact2D c;
        c.overlap = -gap;
        c.normal = u;
        return c;
      }
    }
    if (method == PairMethod::kCommonNormal) {
      Contact2D c = contact_common_normal(ei, ej, opt, warm);
      if (c.converged) return c;
      ++count.failures;
      double lambda = std::nan("");
      c = contact_perram_wertheim(ei, ej, opt, &lambda);
      *warm = std::nan("");
      return c;
    }
    Contact2D c = contact_perram_wertheim(ei, ej, opt, warm);
    if (!c.converged) ++count.failures;
    return c;
  }
  static Contact2D segment(const Particles& p, std::size_t i, Vec2 p0, Vec2 p1, Vec2 n) {
    return contact_segment(body(p, i), p0, p1, n);
  }
  static Contact2D vertex(const Particles& p, std::size_t i, Vec2 v) {
    return contact_vertex(body(p, i), v);
  }
  static Contact2D line(const Particles& p, std::size_t i, Vec2 point, Vec2 n) {
    return contact_line(body(p, i), point, n);
  }
  static double width_across(const Particles& p, std::size_t i, Vec2 dir) {
    return projected_length(body(p, i), dir);
  }
};

struct DiscKernel {
  static constexpr std::string_view name = "disc";
  static Disc body(const Particles& p, std::size_t i) { return {{p.x[i], p.y[i]}, p.b[i]}; }
  static double area(double, double b) { return std::numbers::pi * b * b; }
  static double inertia(double mass, double, double b) { return 0.5 * mass * b * b; }

  static Contact2D pair(const Particles& p, std::size_t i, std::size_t j, PairMethod,
                        const GeometryOptions&, double*, GeometryCounters& count) {
    ++count.evaluations;
    return contact_disc_disc(body(p, i), body(p, j));
  }
  static Contact2D segment(const Particles& p, std::size_t i, Vec2 p0, Vec2 p1, Vec2 n) {
    return contact_disc_segment(body(p, i), p0, p1, n);
  }
  static Contact2D vertex(const Particles& p, std::size_t i, Vec2 v) {
    return contact_disc_vertex(body(p, i), v);
  }
  static Contact2D line(const Particles& p, std::size_t i, Vec2 point, Vec2 n) {
    return contact_disc_line(body(p, i), point, n);
  }
  static double width_across(const Particles& p, std::size_t i, Vec2) { return 2.0 * p.b[i]; }
};

}  // namespace mushy::dem
