#include "dem_service/walls/revolved_profile.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mushy::dem3d {
namespace {

std::string point_text(Vec2 p) {
  std::ostringstream s;
  s << "(" << p.x << ", " << p.y << ")";
  return s.str();
}

// Sutherland–Hodgman against one half-plane z ≥ z0 (keep_above) or z ≤ z0.
std::vector<Vec2> clip(const std::vector<Vec2>& poly, double z0, bool keep_above) {
  auto inside = [&](Vec2 p) { return keep_above ? p.y >= z0 : p.y <= z0; };
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const bool ia = inside(a), ib = inside(b);
    if (ia) out.push_back(a);
    if (ia != ib) {
      const double t = (z0 - a.y) / (b.y - a.y);
      out.push_back(a + (b - a) * t);
    }
  }
  return out;
}

}  // namespace

RevolvedProfile::RevolvedProfile(std::vector<Vec2> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2)
    throw std::invalid_argument("a revolved profile needs at least 2 nodes (one frustum), got " +
                                std::to_string(nodes_.size()));
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    if (!std::isfinite(nodes_[k].x) || !std::isfinite(nodes_[k].y) || nodes_[k].x < 0.0)
      throw std::invalid_argument("revolved profile node " + std::to_string(k) + " = " +
                                  point_text(nodes_[k]) +
                                  ": must be finite with radius r >= 0 (nodes are (r, z))");
    if (k > 0 && norm(nodes_[k] - nodes_[k - 1]) <= 0.0)
      throw std::invalid_argument("revolved profile nodes " + std::to_string(k - 1) + " and " +
                                  std::to_string(k) + " coincide at " + point_text(nodes_[k]) +
                                  ": every segment needs a positive length");
  }
  start_ = target_ = marked_ = nodes_;
}

Vec2 RevolvedProfile::inward_normal(std::size_t s) const {
  return normalized(perp(nodes_[s + 1] - nodes_[s]));
}

Vec2 RevolvedProfile::segment_velocity(std::size_t s, double t) const {
  if (velocity_.empty()) return {};
  return velocity_[s] * (1.0 - t) + velocity_[s + 1] * t;
}

bool RevolvedProfile::reflex(std::size_t k) const {
  if (k == 0 || k + 1 >= nodes_.size()) return false;
  return cross(nodes_[k] - nodes_[k - 1], nodes_[k + 1] - nodes_[k]) < 0.0;
}

std::vector<Vec2> RevolvedProfile::closed_polygon() const {
  std::vector<Vec2> poly = nodes_;
  if (poly.back().x > 0.0) poly.push_back({0.0, poly.back().y});
  if (poly.front().x > 0.0) poly.push_back({0.0, poly.front().y});
  return poly;
}

bool RevolvedProfile::contains(Vec2 p) const {
  const std::vector<Vec2> poly = closed_polygon();
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
  }
  return in;
}

double RevolvedProfile::volume(double zlo, double zhi) const {
  std::vector<Vec2> poly = clip(clip(closed_polygon(), zlo, true), zhi, false);
  // Pappus for each edge: the solid swept by the trapezoid between the edge and the axis.
  double v = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    v += (b.y - a.y) * (a.x * a.x + a.x * b.x + b.x * b.x);
  }
  return std::abs(v) * std::numbers::pi / 3.0;
}

void RevolvedProfile::bounds(Vec2& lo, Vec2& hi) const {
  lo = hi = nodes_.front();
  for (const Vec2 n : nodes_) {
    lo = {std::min(lo.x, n.x), std::min(lo.y, n.y)};
    hi = {std::max(hi.x, n.x), std::max(hi.y, n.y)};
  }
}

double RevolvedProfile::segment_area(std::size_t s) const {
  const Vec2 a = nodes_[s], b = nodes_[s + 1];
  return std::numbers::pi * (a.x + b.x) * norm(b - a);
}

void RevolvedProfile::begin_motion(const std::vector<Vec2>& target, double t0, double duration) {
  if (target.size() != nodes_.size())
    throw std::invalid_argument("revolved profile motion: " + std::to_string(target.size()) +
                                " target nodes for a profile of " + std::to_string(nodes_.size()) +
                                " (the node count is fixed within a run)");
  if (!(duration > 0.0))
    throw std::invalid_argument("revolved profile motion: the duration must be positive");
  RevolvedProfile check(target);  // validates the target profile
  start_ = nodes_;
  target_ = target;
  t0_ = t0;
  duration_ = duration;
  velocity_.resize(nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    velocity_[k] = (target_[k] - start_[k]) / duration;
}

void RevolvedProfile::move_to(double t) {
  if (velocity_.empty()) return;
  const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
  for (std::size_t k = 0; k < nodes_.size(); ++k)
    nodes_[k] = start_[k] + (target_[k] - start_[k]) * s;
}

void RevolvedProfile::end_motion() {
  if (velocity_.empty()) return;
  nodes_ = target_;
  velocity_.clear();
}

double RevolvedProfile::displacement_since_mark() const {
  double d = 0.0;
  for (std::size_t k = 0; k < nodes_.size(); ++k) d = std::max(d, norm(nodes_[k] - marked_[k]));
  return d;
}

void RevolvedProfile::mark() {
  marked_ = nodes_;
}

void RevolvedProfile::write(dem::StateWriter& w) const {
  for (const auto* v : {&nodes_, &start_, &target_, &velocity_, &marked_}) w.put_vec2s(*v);
  w.put_f64(t0_);
  w.put_f64(duration_);
}

void RevolvedProfile::read(dem::StateReader& r) {
  RevolvedProfile p;
  p.nodes_ = r.get_vec2s("profile.nodes");
  const std::size_t n = p.nodes_.size();
  if (n > 0) {
    try {
      RevolvedProfile check(p.nodes_);
    } catch (const std::invalid_argument& e) {
      r.fail(std::string("profile.nodes: ") + e.what());
    }
  }
  // The constructor sets start, target and mark to the nodes; the motion may be under way.
  p.start_ = r.get_vec2s("profile.start", n);
  p.target_ = r.get_vec2s("profile.target", n);
  p.velocity_ = r.get_vec2s("profile.velocity");
  if (!p.velocity_.empty() && p.velocity_.size() != n)
    r.fail("profile.velocity has " + std::to_string(p.velocity_.size()) +
           " entries: expected none or one per node (" + std::to_string(n) + ")");
  p.marked_ = r.get_vec2s("profile.marked", n);
  p.t0_ = r.get_f64("profile.t0");
  p.duration_ = r.get_f64("profile.duration");
  if (!p.velocity_.empty() && !(p.duration_ > 0.0))
    r.fail("profile.duration must be positive while the profile moves");
  *this = std::move(p);
}

}  // namespace mushy::dem3d
