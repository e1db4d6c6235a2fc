#pragma once
// Spheroid against a plane (a flat die). The grain side is {x : (x − point)·inward_normal > 0};
// body 1 is the wall, the normal points from the wall into the grain.
#include "dem_service/shapes/3d/contact3d.h"
#include "dem_service/shapes/3d/spheroid.h"

namespace mushy::dem {

// Deepest point X = support_point(s, −n); δ = h(−n) − (c − p)·n (negative = gap), the signed
// form of the thesis's δ = |BA| − |BC| [4.8] (equal whenever the axis point B lies on the grain
// side, i.e. δ < |BA|); point = X + δ/2 n. Throws std::invalid_argument for a zero normal.
Contact3D contact_spheroid_plane(const Spheroid& s, Vec3 point_on_plane, Vec3 inward_normal);

// The thesis's construction [4.2–4.8], literally, in the element frame (centre at the origin,
// symmetry axis z, minor semi-axis r, aspect α) for the plane a x + b y + c z + d = 0:
//   k = sign(−d/c) √(a² + b² + (αc)²) / r,  A = (a/k, b/k, α²c/k),  B = (0, 0, (α² − 1)c/k),
//   C = (a t, b t, c t + B_z) with t = −(c B_z + d)/(a² + b² + c²),  δ = |BA| − |BC|.
// sign(−d/c) picks the surface point facing the plane only when c > 0, so (a, b, c, d) is first
// negated when c < 0 (the same plane); c = 0 takes sign(−d). For tests and documentation; the
// engine calls contact_spheroid_plane.
struct ThesisPlaneContact {
  Vec3 A, B, C;
  double overlap;
  Vec3 normal;  // N = (−A_x, −A_y, −A_z/α²) normalised [4.16, 4.17]: from the plane into the grain
};
ThesisPlaneContact thesis_plane_contact(double alpha, double r, double a, double b, double c,
                                        double d);

}  // namespace mushy::dem
