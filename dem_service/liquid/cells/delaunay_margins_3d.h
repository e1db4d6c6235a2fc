#pragma once
// Displacement margins of the 3D Delaunay predicates (liquid_cells_3d.cc): while every point of a
// check moves less than its margin, the predicate keeps its sign, so the triangulation need not
// be tested again. Inline: called per check in the hot loop of every move.
#include <algorithm>
#include <array>
#include <cmath>

#include "dem_service/liquid/cells/vec3.h"

namespace mushy::dem::liquid {

// Half the width of the tetrahedron a, b, c, d: while every point moves less than this, no
// plane holds all four, so the orientation keeps its sign. The width of a simplex is attained
// between a vertex and the opposite facet or between two opposite edges: |6V| over the largest
// of the facets' 2 × areas and the opposite edges' |e × f|.
inline double orientation_margin(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  const Vec3 e1 = b - a, e2 = c - a, e3 = d - a;
  const double det = dot(e1, cross(e2, e3));
  const double largest = std::max(
      {norm2(cross(c - b, d - b)), norm2(cross(e2, e3)), norm2(cross(e1, e3)), norm2(cross(e1, e2)),
       norm2(cross(e1, d - c)), norm2(cross(e2, d - b)), norm2(cross(e3, c - b))});
  if (!(largest > 0.0)) return 0.0;
  const double rounding = 1e-13 * norm(e1) * norm(e2) * norm(e3);
  return std::max(0.0, std::abs(det) - rounding) / (2.0 * std::sqrt(largest));
}

// Displacement bound keeping the empty-sphere test of the 5 points p[0..4] (a cell and the
// mirror vertex across one of its facets) on its side. Lifted to the paraboloid (u, |u|²) in
// coordinates centred at the mean and scaled by the largest distance L from it (|u| ≤ 1), the
// 5 points are cospherical or coplanar exactly when the lifted ones lie in a hyperplane. The
// lifted simplex's width is at least |D| / diam³ ≥ |D| / 5^1.5 (D the 4 × 4 determinant of the
// lifted edge vectors, diam ≤ √5); a displacement s ≤ 0.1 (scaled) moves a lifted point by at
// most s √(1 + 2.1²) < 2.33 s, so s < |D| / (2 · 2.33 · 11.18) ≈ |D| / 52 keeps the sign.
inline double sphere_margin(const std::array<Vec3, 5>& p) {
  Vec3 o{};
  for (const Vec3& q : p) o += q;
  o = o / 5.0;
  double l2 = 0.0;
  for (const Vec3& q : p) l2 = std::max(l2, norm2(q - o));
  if (!(l2 > 0.0)) return 0.0;
  const double l = std::sqrt(l2);
  std::array<std::array<double, 4>, 5> u{};
  for (int i = 0; i < 5; ++i) {
    const Vec3 w = (p[i] - o) / l;
    u[i] = {w.x, w.y, w.z, norm2(w)};
  }
  double m[4][4];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) m[i][k] = u[i][k] - u[4][k];
  // 4 × 4 determinant by 2 × 2 minors of the first two rows.
  const double s0 = m[0][0] * m[1][1] - m[1][0] * m[0][1];
  const double s1 = m[0][0] * m[1][2] - m[1][0] * m[0][2];
  const double s2 = m[0][0] * m[1][3] - m[1][0] * m[0][3];
  const double s3 = m[0][1] * m[1][2] - m[1][1] * m[0][2];
  const double s4 = m[0][1] * m[1][3] - m[1][1] * m[0][3];
  const double s5 = m[0][2] * m[1][3] - m[1][2] * m[0][3];
  const double c5 = m[2][2] * m[3][3] - m[3][2] * m[2][3];
  const double c4 = m[2][1] * m[3][3] - m[3][1] * m[2][3];
  const double c3 = m[2][1] * m[3][2] - m[3][1] * m[2][2];
  const double c2 = m[2][0] * m[3][3] - m[3][0] * m[2][3];
  const double c1 = m[2][0] * m[3][2] - m[3][0] * m[2][2];
  const double c0 = m[2][0] * m[3][1] - m[3][0] * m[2][1];
  const double det = s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0;
  const double s = std::min(0.1, std::max(0.0, std::abs(det) - 1e-12) / 53.0);
  return s * l;
}

}  // namespace mushy::dem::liquid
