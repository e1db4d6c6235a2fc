#include "dem_service/scenes/meridian_profile.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mushy::dem {

std::vector<Vec2> meridian_profile(const v1::InterfaceState& s) {
  const int n = s.coords_size() / 2;
  if (n < 3 || s.coords_size() % 2 != 0)
    throw std::invalid_argument("axisymmetric interface needs at least 3 nodes as x,y pairs, got " +
                                std::to_string(s.coords_size()) + " coordinates");
  std::vector<Vec2> poly(static_cast<std::size_t>(n));
  double area2 = 0.0;
  for (int k = 0; k < n; ++k) poly[k] = {s.coords(2 * k), s.coords(2 * k + 1)};
  for (int k = 0; k < n; ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (!(area2 > 0.0))
    throw std::invalid_argument("axisymmetric interface: the section must run counter-clockwise");
  // Edges entering the half x ≥ 0 (x_a < 0 ≤ x_b) and leaving it: a counter-clockwise section
  // enters at the bottom and leaves at the top. A node exactly on the axis counts on the right.
  auto right = [](Vec2 p) { return p.x >= 0.0; };
  int enter = -1, leave = -1, entries = 0, exits = 0;
  for (int k = 0; k < n; ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    if (!right(a) && right(b)) enter = k, ++entries;
    if (right(a) && !right(b)) leave = k, ++exits;
  }
  if (entries != 1 || exits != 1)
    throw std::invalid_argument(
        "axisymmetric interface: the section must cross the axis x = 0 exactly twice (found " +
        std::to_string(entries + exits) + " crossings)");
  auto axis_point = [&](int k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % n];
    const double t = -a.x / (b.x - a.x);
    return Vec2{0.0, a.y + t * (b.y - a.y)};
  };
  std::vector<Vec2> out;
  auto push = [&](Vec2 p) {
    if (!out.empty() && std::hypot(p.x - out.back().x, p.y - out.back().y) <= 0.0) return;
    out.push_back(p);
  };
  const Vec2 first = poly[(enter + 1) % n];
  if (first.x > 0.0) push(axis_point(enter));
  for (int k = (enter + 1) % n;; k = (k + 1) % n) {
    push({std::max(0.0, poly[k].x), poly[k].y});
    if (k == leave) break;
  }
  if (poly[leave].x > 0.0) push(axis_point(leave));
  if (out.size() < 2)
    throw std::invalid_argument("axisymmetric interface: its half x >= 0 has fewer than 2 nodes");
  return out;
}

double revolved_area(const std::vector<Vec2>& profile) {
  double area = 0.0;
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    const Vec2 a = profile[k], b = profile[k + 1];
    area += std::numbers::pi * (a.x + b.x) * std::hypot(b.x - a.x, b.y - a.y);
  }
  return area;
}

}  // namespace mushy::dem
