#pragma once
// Sphere contacts in closed form, returning the same record as the spheroid routines (the
// baseline of the benchmark, the α → 1 limit in the tests, and the sphere scenes of chapter 6).
// Plane: the grain side is {x : (x − point)·inward_normal > 0}; the normal of the record points
// from the wall into the grain.
#include "dem_service/shapes/3d/contact3d.h"
#include "dem_service/shapes/3d/spheroid.h"
#include "dem_service/shapes/contact_records.h"
#include "dem_service/shapes/unit_normal.h"

namespace mushy::dem {

// δ = R_i + R_j − |c_j − c_i|; coincident centres take the normal (1, 0, 0).
inline Contact3D contact_sphere_sphere(const Sphere& i, const Sphere& j) {
  return internal::ball_ball<Contact3D>(i.centre, i.radius, j.centre, j.radius,
                                        Vec3{1.0, 0.0, 0.0});
}

inline Contact3D contact_sphere_plane(const Sphere& s, Vec3 point_on_plane, Vec3 inward_normal) {
  const Vec3 n = internal::unit_wall_normal(inward_normal, "contact_sphere_plane");
  return internal::ball_wall<Contact3D>(s.centre, s.radius, point_on_plane, n);
}

}  // namespace mushy::dem
