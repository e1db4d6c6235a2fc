#pragma once
// Geometry of one liquid cell: a Delaunay triangle of disc centres (2D) or tetrahedron of sphere
// centres (3D). Grains are assumed to lie in the cell's corner near their own vertex (the
// thesis's picture): a grain's part inside the cell is the sector / cone of the cell's angle at
// that vertex. Where a grain reaches past the opposite side, or two grains overlap, the liquid
// measure is approximate and is clamped at zero.
#include <array>

#include "dem_service/liquid/cells/vec3.h"
#include "support/vec2.h"

namespace mushy::dem::liquid {

// Cell of N vertices in dimension Vec; facet j is the one opposite vertex j (CGAL's convention).
template <class Vec, int N>
struct CellShape {
  double size = 0.0;          // S: area (2D) or volume (3D)
  double liquid = 0.0;        // S minus the grains' sectors / cones inside it, ≥ 0
  double circumradius = 0.0;  // for the alpha-shape criterion
  Vec centroid{};
  bool degenerate = false;       // fails the thesis's shape criterion
  std::array<double, N> open{};  // L: open gap width (2D) / open area (3D) of facet j
  // Force on vertex j's grain from a unit pressure in this cell ([5.7] / [6.7]).
  std::array<Vec, N> unit_force{};
};

// Interior angles (rad) at a, b, c.
std::array<double, 3> triangle_angles(Vec2 a, Vec2 b, Vec2 c);

// Open gap width on the edge a–b between discs of radii ra, rb: |b − a| − ra − rb, zero where
// they overlap.
double gap_width(Vec2 a, Vec2 b, double ra, double rb);

// [5.7] F_p = P r √(2(1 − cos κ)) n_p on the disc at c (radius r) from pressure pressure in the
// cell whose edges at c go to a and b. κ is the cell's angle at c (the arc of the disc inside
// the cell), n_p the unit vector from the arc's midpoint towards c (minus the bisector of the
// angle). r √(2(1 − cos κ)) n_p = −∫ n dS over the arc exactly, so the formula is the uniform
// pressure's resultant on that arc.
Vec2 arc_pressure_force_2d(double pressure, Vec2 c, double r, Vec2 a, Vec2 b);

// The triangle a, b, c (any orientation) with discs of radii r: area, liquid area, gap widths,
// unit forces (times thickness), degeneracy by the angle bounds (degrees).
CellShape<Vec2, 3> triangle_cell(const std::array<Vec2, 3>& x, const std::array<double, 3>& r,
                                 double min_angle_deg, double max_angle_deg, double thickness);

// Solid angles (sr) of the tetrahedron at each vertex (Van Oosterom–Strackee).
std::array<double, 4> tetrahedron_solid_angles(const std::array<Vec3, 4>& x);

// h_j / h_reg for each vertex j: h_j the height over facet j, h_reg that of the regular
// tetrahedron of equal volume.
std::array<double, 4> tetrahedron_height_ratios(const std::array<Vec3, 4>& x);

// Open area of the triangle a, b, c between spheres of radii ra, rb, rc centred at its
// vertices: the triangle minus the great-circle sectors of its angles, ≥ 0.
double open_face_area(Vec3 a, Vec3 b, Vec3 c, double ra, double rb, double rc);

// [6.7] F_p = −∫ P n dS over the part of the sphere (centre c, radius r) inside the cone of the
// tetrahedron at c spanned by a, b, d. Exact for uniform P: by the divergence theorem the
// spherical patch's vector area equals minus that of the cone's three flat sectors (area
// ½ r² θ, θ the angle between two edges; normal out of the cone), so
// F_p = P Σ_sectors ½ r² θ n_out.
Vec3 cone_pressure_force_3d(double pressure, Vec3 c, double r, Vec3 a, Vec3 b, Vec3 d);

// Interior dihedral angles (rad) at the edges 01, 02, 03, 12, 13, 23.
std::array<double, 6> tetrahedron_dihedral_angles(const std::array<Vec3, 4>& x);

// The tetrahedron with spheres of radii r at its vertices; degenerate by the height-ratio bounds.
CellShape<Vec3, 4> tetrahedron_cell(const std::array<Vec3, 4>& x, const std::array<double, 4>& r,
                                    double height_ratio_min, double height_ratio_max);

}  // namespace mushy::dem::liquid
