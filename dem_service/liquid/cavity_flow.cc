#include "dem_service/liquid/cavity_flow.h"

#include <algorithm>
#include <cmath>

namespace mushy::dem::liquid {

// The loops are split so that the products and quotients over the nodes run as packed
// (SIMD) operations, which round exactly as the scalar ones; the sums stay in node order. The
// result is bit for bit that of the plain single loop (cavity_flow_test checks it).
Vec2 mean_value_velocity(const std::vector<Vec2>& nodes, const std::vector<Vec2>& velocity,
                         Vec2 x) {
  const std::size_t n = nodes.size();
  // Distances below this (relative to the node's distance scale) count as on the wall.
  constexpr double kOnWall = 1e-12;
  // Called per grain per step: the scratch arrays are reused, not allocated each time.
  thread_local std::vector<double> r, cr, dt, half_tan;
  r.resize(n);
  cr.resize(n);
  dt.resize(n);
  half_tan.resize(n);
  double* const rr = r.data();
  for (std::size_t i = 0; i < n; ++i) rr[i] = norm(nodes[i] - x);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, rr[i]);
  for (std::size_t i = 0; i < n; ++i)
    if (rr[i] <= kOnWall * scale) return velocity[i];
  // tan(α_i / 2) = (d_i × d_{i+1}) / (|d_i||d_{i+1}| + d_i · d_{i+1}), signed, so the weights
  // hold for either orientation and for a point inside a non-convex cavity.
  double* const c = cr.data();
  double* const d = dt.data();
  const auto edge = [&](std::size_t i, std::size_t j) {
    const Vec2 a = nodes[i] - x, b = nodes[j] - x;
    c[i] = cross(a, b);
    d[i] = dot(a, b);
  };
  for (std::size_t i = 0; i + 1 < n; ++i) edge(i, i + 1);
  edge(n - 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + 1 == n ? 0 : i + 1;
    if (std::abs(c[i]) <= kOnWall * rr[i] * rr[j] && d[i] < 0.0) {  // on edge i: its velocity
      const double t = rr[i] / (rr[i] + rr[j]);
      return velocity[i] * (1.0 - t) + velocity[j] * t;
    }
  }
  double* const h = half_tan.data();
  for (std::size_t i = 0; i + 1 < n; ++i) h[i] = c[i] / (rr[i] * rr[i + 1] + d[i]);
  h[n - 1] = c[n - 1] / (rr[n - 1] * rr[0] + d[n - 1]);
  // The weights, then their sums in node order.
  double* const w = d;  // d is not needed any more
  w[0] = (h[n - 1] + h[0]) / rr[0];
  for (std::size_t i = 1; i < n; ++i) w[i] = (h[i - 1] + h[i]) / rr[i];
  Vec2 sum{};
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum = sum + velocity[i] * w[i];
    total += w[i];
  }
  return sum / total;
}

// The plain single loop the one above is checked against, bit for bit.
Vec2 mean_value_velocity_reference(const std::vector<Vec2>& nodes,
                                   const std::vector<Vec2>& velocity, Vec2 x) {
  const std::size_t n = nodes.size();
  constexpr double kOnWall = 1e-12;
  std::vector<double> r(n), half_tan(n);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = norm(nodes[i] - x);
    scale = std::max(scale, r[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (r[i] <= kOnWall * scale) return velocity[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const Vec2 a = nodes[i] - x, b = nodes[j] - x;
    const double c = cross(a, b), d = dot(a, b);
    if (std::abs(c) <= kOnWall * r[i] * r[j] && d < 0.0) {
      const double t = r[i] / (r[i] + r[j]);
      return velocity[i] * (1.0 - t) + velocity[j] * t;
    }
    half_tan[i] = c / (r[i] * r[j] + d);
  }
  Vec2 sum{};
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = (half_tan[(i + n - 1) % n] + half_tan[i]) / r[i];
    sum = sum + velocity[i] * w;
    total += w;
  }
  return sum / total;
}

Vec2 meridian_mean_value_velocity(const std::vector<Vec2>& nodes, const std::vector<Vec2>& velocity,
                                  Vec2 rz) {
  // The profile's end nodes lie on the axis; the cyclic polygon closes along it, where the
  // interpolation is linear between the ends, as an axisymmetric affine motion is.
  return mean_value_velocity(nodes, velocity, rz);
}

}  // namespace mushy::dem::liquid
