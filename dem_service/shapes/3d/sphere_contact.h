#pragma once
// Sphere contacts in closed form, returning the same record as the spheroid routines (the
// baseline of the benchmark, the α → 1 limit in the tests, and the sphere scenes of chapter 6).
// Plane: the grain side is {x : (x − point)·inward_normal > 0}; the normal of the record points
// from the wall into the grain.
#include "dem_service/shapes/3d/contact3d.h"
#include "dem_service/shapes/3d/internal/wall_checks.h"
#include "dem_service/shapes/3d/spheroid.h"

namespace mushy::dem {

// δ = R_i + R_j − |c_j − c_i|; coincident centres take the normal (1, 0, 0).
inline Contact3D contact_sphere_sphere(const Sphere& i, const Sphere& j) {
  const Vec3 d = j.centre - i.centre;
  const double dist = norm(d);
  const Vec3 n = dist > 0.0 ? d / dist : Vec3{1.0, 0.0, 0.0};
  Contact3D c;
  c.normal = n;
  c.overlap = i.radius + j.radius - dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * ((i.centre + i.radius * n) + (j.centre - j.radius * n));
  return c;
}

inline Contact3D contact_sphere_plane(const Sphere& s, Vec3 point_on_plane, Vec3 inward_normal) {
  const Vec3 n = internal::unit_plane_normal(inward_normal, "contact_sphere_plane");
  Contact3D c;
  c.normal = n;
  c.overlap = s.radius - dot(s.centre - point_on_plane, n);
  c.touching = c.overlap > 0.0;
  c.point = s.centre - (s.radius - 0.5 * c.overlap) * n;
  return c;
}

}  // namespace mushy::dem
