#include "dem_service/walls/wall_polygon.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace mushy::dem {

double signed_area(const std::vector<Vec2>& poly) {
  double s = 0.0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) s += cross(poly[i], poly[(i + 1) % n]);
  return 0.5 * s;
}

WallPolygon::WallPolygon(std::vector<Vec2> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 3)
    throw std::invalid_argument("interface polygon needs at least 3 nodes, got " +
                                std::to_string(nodes_.size()));
  if (!(signed_area(nodes_) > 0.0))
    throw std::invalid_argument(
        "interface polygon must be counter-clockwise with positive area (its left normals point "
        "into the cavity)");
  mark();
}

void WallPolygon::begin_motion(const std::vector<Vec2>& target, double t0, double duration) {
  if (target.size() != nodes_.size())
    throw std::invalid_argument("interface changed its node count from " +
                                std::to_string(nodes_.size()) + " to " +
                                std::to_string(target.size()) +
                                " within one increment; remeshed interfaces must be re-sent whole");
  if (!(duration > 0.0)) throw std::invalid_argument("increment duration must be positive");
  start_ = nodes_;
  target_ = target;
  t0_ = t0;
  duration_ = duration;
  velocity_.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    velocity_[i] = (target_[i] - start_[i]) / duration_;
}

void WallPolygon::move_to(double t) {
  if (target_.empty()) return;
  const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    nodes_[i] = start_[i] + (target_[i] - start_[i]) * s;
}

void WallPolygon::end_motion() {
  if (target_.empty()) return;
  nodes_ = target_;
  velocity_.assign(nodes_.size(), Vec2{});
  start_.clear();
  target_.clear();
}

Vec2 WallPolygon::inward_normal(std::size_t e) const {
  return normalized(perp(edge_end(e) - edge_start(e)));
}

Vec2 WallPolygon::edge_velocity(std::size_t e, Vec2 point) const {
  if (velocity_.empty()) return {};
  const Vec2 p0 = edge_start(e), d = edge_end(e) - p0;
  const double len2 = norm2(d);
  const double s = len2 > 0.0 ? std::clamp(dot(point - p0, d) / len2, 0.0, 1.0) : 0.0;
  const std::size_t e1 = (e + 1) % nodes_.size();
  return velocity_[e] * (1.0 - s) + velocity_[e1] * s;
}

bool WallPolygon::reflex(std::size_t i) const {
  const std::size_t n = nodes_.size();
  const Vec2 prev = nodes_[(i + n - 1) % n], cur = nodes_[i], next = nodes_[(i + 1) % n];
  return cross(cur - prev, next - cur) < 0.0;
}

double WallPolygon::area() const {
  return signed_area(nodes_);
}

double WallPolygon::perimeter() const {
  double p = 0.0;
  for (std::size_t e = 0; e < nodes_.size(); ++e) p += norm(edge_end(e) - edge_start(e));
  return p;
}

bool WallPolygon::contains(Vec2 p) const {
  bool inside = false;
  for (std::size_t i = 0, n = nodes_.size(), j = n - 1; i < n; j = i++) {
    const Vec2 a = nodes_[i], b = nodes_[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x)
      inside = !inside;
  }
  return inside;
}

void WallPolygon::bounds(Vec2& lo, Vec2& hi) const {
  lo = hi = nodes_.front();
  for (const Vec2 p : nodes_) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
}

double WallPolygon::displacement_since_mark() const {
  double d2 = 0.0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) d2 = std::max(d2, norm2(nodes_[i] - marked_[i]));
  return std::sqrt(d2);
}

void WallPolygon::mark() {
  marked_ = nodes_;
}

void WallPolygon::write(StateWriter& w) const {
  for (const auto* v : {&nodes_, &start_, &target_, &velocity_, &marked_}) w.put_vec2s(*v);
  w.put_f64(t0_);
  w.put_f64(duration_);
}

void WallPolygon::read(StateReader& r) {
  WallPolygon p;
  p.nodes_ = r.get_vec2s("wall.nodes");
  const std::size_t n = p.nodes_.size();
  // Empty (no polygon, or no motion under way) or one per node.
  auto optional_per_node = [&](const char* what) {
    std::vector<Vec2> v = r.get_vec2s(what);
    if (!v.empty() && v.size() != n)
      r.fail(std::string(what) + " has " + std::to_string(v.size()) +
             " entries: expected none or one per node (" + std::to_string(n) + ")");
    return v;
  };
  p.start_ = optional_per_node("wall.start");
  p.target_ = optional_per_node("wall.target");
  p.velocity_ = optional_per_node("wall.velocity");
  p.marked_ = r.get_vec2s("wall.marked", n);
  p.t0_ = r.get_f64("wall.t0");
  p.duration_ = r.get_f64("wall.duration");
  *this = std::move(p);
}

}  // namespace mushy::dem
