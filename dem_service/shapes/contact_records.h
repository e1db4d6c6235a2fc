#pragma once
// Contact records built the same way in 2D (Vec2, Contact2D) and 3D (Vec3, Contact3D): from two
// surface points on a normal line, and the closed forms of a round grain (disc or sphere)
// against another, a flat wall (line or plane) and a point (a polygon's corner, a revolved
// wall's ring edge). Internal to shapes/.
#include <cstddef>
#include <limits>

namespace mushy::dem::internal {

// Record from the two surface points on a normal line (X_i on body 1, X_j on body 2):
// δ = (X_i − X_j)·n, point = their midpoint.
template <class Record, class Vec>
Record record_from_points(Vec n, Vec xi, Vec xj) {
  Record c;
  c.normal = n;
  c.overlap = dot(xi - xj, n);
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * (xi + xj);
  return c;
}

// Coincident centres: r prefers no direction, so of the candidates take the normal with the
// least overlap sum(n) = h_i(n) + h_j(n) (the cheapest way out); the first on ties.
template <class Vec, std::size_t K, class Sum>
Vec least_overlap_normal(const Vec (&candidates)[K], Sum sum) {
  Vec best = candidates[0];
  double best_sum = std::numeric_limits<double>::infinity();
  for (const Vec n : candidates) {
    const double s = sum(n);
    if (s < best_sum) {
      best_sum = s;
      best = n;
    }
  }
  return best;
}

// Round grains i and j: δ = r_i + r_j − |c_j − c_i|, the normal from i to j (`fallback` for
// coincident centres), the point halfway between the surface points on the centre line.
template <class Record, class Vec>
Record ball_ball(Vec ci, double ri, Vec cj, double rj, Vec fallback) {
  const Vec d = cj - ci;
  const double dist = norm(d);
  const Vec n = dist > 0.0 ? d / dist : fallback;
  Record c;
  c.normal = n;
  c.overlap = ri + rj - dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * ((ci + ri * n) + (cj - rj * n));
  return c;
}

// Round grain against the flat wall through point_on_wall with unit normal unit_n into the
// grain's side: δ = r − (c − point_on_wall)·n, point halfway into the overlap.
template <class Record, class Vec>
Record ball_wall(Vec centre, double r, Vec point_on_wall, Vec unit_n) {
  Record c;
  c.normal = unit_n;
  c.overlap = r - dot(centre - point_on_wall, unit_n);
  c.touching = c.overlap > 0.0;
  c.point = centre - (r - 0.5 * c.overlap) * unit_n;
  return c;
}

// Round grain against the point q: δ = r − |c − q|, the normal from q toward c (`fallback` when
// c = q), the point halfway between q and the grain's surface point on that line.
template <class Record, class Vec>
Record ball_point(Vec centre, double r, Vec q, Vec fallback) {
  const Vec v = centre - q;
  const double dist = norm(v);
  const Vec n = dist > 0.0 ? v / dist : fallback;
  Record c;
  c.normal = n;
  c.overlap = r - dist;
  c.touching = c.overlap > 0.0;
  c.point = 0.5 * (q + (centre - r * n));
  return c;
}

}  // namespace mushy::dem::internal
