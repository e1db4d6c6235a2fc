#pragma once
// The two flat rigid dies of a billet upset directly between them (no capsule), both engines:
// planes across the pressing axis (y in 2D, z in 3D) at positions along it; the lower die pushes
// up (normal +axis), the upper one down. Each moves linearly in time within an advance.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dem_service/state/state_file.h"
#include "support/vec2.h"
#include "support/vec3.h"

namespace mushy::dem {

// The pressing axis of each vector type: the point at position s on it, and its key in state
// files.
template <class Vec>
struct PressingAxis;
template <>
struct PressingAxis<Vec2> {
  static Vec2 at(double s) { return {0.0, s}; }
  static constexpr const char* kKey = "dies.y";
};
template <>
struct PressingAxis<Vec3> {
  static Vec3 at(double s) { return {0.0, 0.0, s}; }
  static constexpr const char* kKey = "dies.z";
};

template <class Vec>
class DiePlanesOf {
  using Axis = PressingAxis<Vec>;

 public:
  DiePlanesOf() = default;
  DiePlanesOf(double lower, double upper)
      : s_{lower, upper}, start_(s_), target_(s_), marked_(s_) {}

  bool empty() const { return s_.empty(); }
  std::size_t size() const { return s_.size(); }
  Vec point(std::size_t k) const { return Axis::at(s_[k]); }
  Vec inward_normal(std::size_t k) const { return Axis::at(k == 0 ? 1.0 : -1.0); }
  Vec velocity(std::size_t k) const { return Axis::at(velocity_.empty() ? 0.0 : velocity_[k]); }
  double lower() const { return s_[0]; }
  double upper() const { return s_[1]; }

  void begin_motion(double lower, double upper, double t0, double duration) {
    start_ = s_;
    target_ = {lower, upper};
    t0_ = t0;
    duration_ = duration;
    velocity_ = {(lower - s_[0]) / duration, (upper - s_[1]) / duration};
  }
  void move_to(double t) {
    if (velocity_.empty()) return;
    const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
    for (std::size_t k = 0; k < s_.size(); ++k) s_[k] = start_[k] + (target_[k] - start_[k]) * s;
  }
  void end_motion() {
    if (velocity_.empty()) return;
    s_ = target_;
    velocity_.clear();
  }
  double displacement_since_mark() const {
    double d = 0.0;
    for (std::size_t k = 0; k < s_.size(); ++k) d = std::max(d, std::abs(s_[k] - marked_[k]));
    return d;
  }
  void mark() { marked_ = s_; }

  // Checkpoint (state_file.h): the planes, the motion under way (if any) and the rebuild mark.
  // read() checks the sizes (none or two planes) and replaces *this only when all is read.
  void write(StateWriter& w) const {
    for (const auto* v : {&s_, &start_, &target_, &velocity_, &marked_}) w.put_doubles(*v);
    w.put_f64(t0_);
    w.put_f64(duration_);
  }
  void read(StateReader& r) {
    const std::string key = Axis::kKey;  // for the messages
    DiePlanesOf d;
    d.s_ = r.get_doubles(Axis::kKey);
    if (!d.s_.empty() && d.s_.size() != 2)
      r.fail(key + " holds " + std::to_string(d.s_.size()) + " planes: must be 0 or 2");
    d.start_ = r.get_doubles("dies.start", d.s_.size());
    d.target_ = r.get_doubles("dies.target", d.s_.size());
    d.velocity_ = r.get_doubles("dies.velocity");
    if (!d.velocity_.empty() && d.velocity_.size() != d.s_.size())
      r.fail("dies.velocity must be empty or one per plane");
    d.marked_ = r.get_doubles("dies.marked", d.s_.size());
    d.t0_ = r.get_f64("dies.t0");
    d.duration_ = r.get_f64("dies.duration");
    if (d.s_.size() == 2 && !(d.s_[1] > d.s_[0]))
      r.fail(key + ": the upper die must be above the lower one");
    if (!d.velocity_.empty() && !(d.duration_ > 0.0))
      r.fail("dies.duration must be positive while the dies move");
    *this = std::move(d);
  }

 private:
  std::vector<double> s_, start_, target_, velocity_, marked_;  // positions on the axis
  double t0_ = 0.0, duration_ = 1.0;
};

using DiePlanes = DiePlanesOf<Vec2>;
using DiePlanes3D = DiePlanesOf<Vec3>;

}  // namespace mushy::dem

namespace mushy::dem3d {
using dem::DiePlanes3D;
}  // namespace mushy::dem3d
