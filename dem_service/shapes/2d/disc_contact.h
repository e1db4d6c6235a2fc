#pragma once
// Disc contacts in closed form, returning the same record as the ellipse routines (for
// comparisons and the disc scenes of chapters 5-6). Conventions as in ellipse_wall.h.
#include "dem_service/shapes/2d/contact2d.h"
#include "dem_service/shapes/2d/wall_checks.h"
#include "dem_service/shapes/contact_records.h"
#include "support/vec2.h"

namespace mushy::dem {

struct Disc {
  Vec2 centre;
  double r = 1.0;
};

// δ = r_i + r_j − |c_j − c_i|; coincident centres take the normal (1, 0).
inline Contact2D contact_disc_disc(const Disc& i, const Disc& j) {
  return internal::ball_ball<Contact2D>(i.centre, i.r, j.centre, j.r, Vec2{1.0, 0.0});
}

inline Contact2D contact_disc_line(const Disc& d, Vec2 point_on_line, Vec2 inward_normal) {
  const Vec2 n = internal::unit_wall_normal(inward_normal, "contact_disc_line");
  return internal::ball_wall<Contact2D>(d.centre, d.r, point_on_line, n);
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
  return internal::ball_point<Contact2D>(d.centre, d.r, p, Vec2{1.0, 0.0});
}

}  // namespace mushy::dem
