#include "dem_service/shapes/2d/ellipse_wall.h"

#include "dem_service/shapes/2d/wall_checks.h"

namespace mushy::dem {
namespace {

Contact2D line_record(const Ellipse& e, Vec2 p, Vec2 n) {
  const Vec2 deepest = support_point(e, -n);
  Contact2D c;
  c.normal = n;
  c.overlap = support(e, -n) - dot(e.centre - p, n);
  c.touching = c.overlap > 0.0;
  c.point = deepest + (0.5 * c.overlap) * n;  // halfway to the line
  return c;
}

}  // namespace

Contact2D contact_line(const Ellipse& e, Vec2 point_on_line, Vec2 inward_normal) {
  return line_record(e, point_on_line, internal::unit_wall_normal(inward_normal, "contact_line"));
}

Contact2D contact_segment(const Ellipse& e, Vec2 p0, Vec2 p1, Vec2 inward_normal) {
  const Vec2 n = internal::unit_wall_normal(inward_normal, "contact_segment");
  const double t = internal::segment_parameter(p0, p1, n, support_point(e, -n), "contact_segment");
  if (t < 0.0 || t > 1.0) return Contact2D{};
  return line_record(e, p0, n);
}

Contact2D contact_vertex(const Ellipse& e, Vec2 p) {
  const Vec2 q = closest_boundary_point(e, p);
  Contact2D c;
  c.normal = -normal_at_point(e, q);
  const double dist = norm(q - p);
  c.overlap = contains(e, p) ? dist : -dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * (p + q);
  return c;
}

}  // namespace mushy::dem
