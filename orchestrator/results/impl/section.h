// Geometry of the 3D frames' cut through the axis (the plane y = 0 in space): the exact plane
// section of a prolate spheroid (an ellipse, from the quadric restricted to the plane), the
// section of a tetrahedron (a triangle or a quadrilateral), and the grain orientation helpers
// (symmetry axis <-> quaternion). Private to mushy_results; exposed for the snapshots and tests.
#pragma once

#include <array>
#include <optional>
#include <vector>

namespace mushy::results::internal {

using Vec3 = std::array<double, 3>;
using Quaternion = std::array<double, 4>;  // w, x, y, z

// An ellipse in the section plane's coordinates (u, v) = (x, z) of space.
struct Ellipse {
  double cu = 0, cv = 0;  // centre
  double a = 0, b = 0;    // semi-axes, a along `angle`, b perpendicular
  double angle = 0;       // rad, the a axis from +u towards +v
};

// The section of the spheroid (p − c)ᵀ M (p − c) = 1, M = I/b² + (1/a² − 1/b²) n nᵀ (n the unit
// symmetry axis, a the semi-axis along it, b across), by the plane y = 0; none when the plane
// misses it (or touches it at one point). A sphere (a = b = r) at distance d gives a circle of
// radius sqrt(r² − d²). Throws std::invalid_argument for a zero axis or a non-positive semi-axis.
std::optional<Ellipse> spheroid_section_y0(const Vec3& centre, const Vec3& axis, double a,
                                           double b);

// The section of a tetrahedron by y = 0: the polygon (u, v) = (x, z) of the points where its
// edges cross the plane (vertices on the plane included), convex, counter-clockwise in (u, v);
// empty when the plane does not cut it in an area (fewer than three distinct points).
std::vector<std::array<double, 2>> tetrahedron_section_y0(const std::array<Vec3, 4>& vertices);

// The body z axis turned into space by q (normalised first): the grain's symmetry axis.
Vec3 axis_from_quaternion(const Quaternion& q);
// The shortest rotation taking +z onto the unit vector along `axis` (a spheroid's orientation
// up to its own spin, which does not change its shape).
Quaternion quaternion_from_axis(const Vec3& axis);
// |sin φ| for φ the angle between the axis and z (the upsetting direction): sqrt(1 − n_z²) of
// the unit axis n [2.8]; NaN for a zero or non-finite axis.
double sin_phi_3d(const Vec3& axis);

// For display only (snapshots, the ParaView view): an axisymmetric interface is stored as its
// meridian profile (x = ρ >= 0 pairs, from the axis at the bottom to the axis at the top); the
// pictures show the whole section through the axis, the profile then its mirror image ρ -> −ρ
// back down without the axis nodes, a closed polygon. Coordinates that are not such a profile
// (plane strain's whole section, a version-1 file's) come back as they are.
std::vector<double> whole_section(const std::vector<double>& coords);

}  // namespace mushy::results::internal
