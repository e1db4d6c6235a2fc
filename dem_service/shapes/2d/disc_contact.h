#pragma once
// Disc contacts in closed form, returning the same record as the ellipse routines (for
// comparisons and the disc scenes of chapters 5-6). Conventions as in ellipse_wall.h.
#include "dem_service/shapes/2d/contact2d.h"
#include "dem_service/shapes/2d/wall_checks.h"
#include "support/vec2.h"

namespace mushy::dem {

struct Disc {
  Vec2 centre;
  double r = 1.0;
};

// δ = r_i + r_j − |c_j − c_i|; coincident centres take the normal (1, 0).
inline Contact2D contact_disc_disc(const Disc& i, const Disc& j) {
  const Vec2 d = j.centre - i.centre;
  const double dist = norm(d);
  const Vec2 n = dist > 0.0 ? d / dist : Vec2{1.0, 0.0};
  Contact2D c;
  c.normal = n;
  c.overlap = i.r + j.r - dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * ((i.centre + i.r * n) + (j.centre - j.r * n));
  return c;
}

inline Contact2D contact_disc_line(const Disc& d, Vec2 point_on_line, Vec2 inward_normal) {
  const Vec2 n = internal::unit_wall_normal(inward_normal, "contact_disc_line");
  Contact2D c;
  c.normal = n;
  c.overlap = d.r - dot(d.centre - point_on_line, n);
  c.touching = c.overlap > 0.0;
  c.point = d.centre - (d.r - 0.5 * c.overlap) * n;
  return c;
}

// Line contact only when the centre projects inside [p0, p1]; else an empty record.
inline Contact2D contact_disc_segment(const Disc& d, Vec2 p0, Vec2 p1, Vec2 inward_normal) {
  const Vec2 n = internal::unit_wall_normal(inward_normal, "contact_disc_segment");
  const double t = internal::segment_parameter(p0, p1, n, d.centre, "contact_disc_segment");
  if (t < 0.0 || t > 1.0) return Contact2D{};
  return contact_disc_line(d, p0, n);
}

// Corner p: δ = r − |c − p|, normal from p toward the centre (a corner at the centre takes
// (1, 0)), point halfway between p and the disc's surface point on that line.
inline Contact2D contact_disc_vertex(const Disc& d, Vec2 p) {
  const Vec2 v = d.centre - p;
  const double dist = norm(v);
  const Vec2 n = dist > 0.0 ? v / dist : Vec2{1.0, 0.0};
  Contact2D c;
  c.normal = n;
  c.overlap = d.r - dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * (p + (d.centre - d.r * n));
  return c;
}

}  // namespace mushy::dem
