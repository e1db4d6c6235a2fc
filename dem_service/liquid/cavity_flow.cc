#include "dem_service/liquid/cavity_flow.h"

#include <algorithm>
#include <cmath>

namespace mushy::dem::liquid {

Vec2 mean_value_velocity(const std::vector<Vec2>& nodes, const std::vector<Vec2>& velocity,
                         Vec2 x) {
  const std::size_t n = nodes.size();
  // Distances below this (relative to the node's distance scale) count as on the wall.
  constexpr double kOnWall = 1e-12;
  // Called per grain per step: the scratch arrays are reused, not allocated each time.
  thread_local std::vector<double> r, half_tan;
  r.resize(n);
  half_tan.resize(n);
  double scale = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = norm(nodes[i] - x);
    scale = std::max(scale, r[i]);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (r[i] <= kOnWall * scale) return velocity[i];
  // tan(α_i / 2) = (d_i × d_{i+1}) / (|d_i||d_{i+1}| + d_i · d_{i+1}), signed, so the weights
  // hold for either orientation and for a point inside a non-convex cavity.
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const Vec2 a = nodes[i] - x, b = nodes[j] - x;
    const double c = cross(a, b), d = dot(a, b);
    if (std::abs(c) <= kOnWall * r[i] * r[j] && d < 0.0) {  // on edge i: the wall's velocity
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
