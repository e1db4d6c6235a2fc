#pragma once
// Flat rigid dies as planes y = const (a billet upset directly between them, no capsule): the
// lower die pushes up (normal +y), the upper die down (normal −y). Each moves linearly in time
// between increments, as the interface polygon does.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "dem_service/state/state_file.h"
#include "support/vec2.h"

namespace mushy::dem {

class DiePlanes {
 public:
  DiePlanes() = default;
  DiePlanes(double lower, double upper) : y_{lower, upper}, start_(y_), target_(y_), marked_(y_) {}

  bool empty() const { return y_.empty(); }
  std::size_t size() const { return y_.size(); }
  Vec2 point(std::size_t k) const { return {0.0, y_[k]}; }
  Vec2 inward_normal(std::size_t k) const { return {0.0, k == 0 ? 1.0 : -1.0}; }
  Vec2 velocity(std::size_t k) const { return {0.0, velocity_.empty() ? 0.0 : velocity_[k]}; }
  double lower() const { return y_[0]; }
  double upper() const { return y_[1]; }

  void begin_motion(double lower, double upper, double t0, double duration) {
    start_ = y_;
    target_ = {lower, upper};
    t0_ = t0;
    duration_ = duration;
    velocity_ = {(lower - y_[0]) / duration, (upper - y_[1]) / duration};
  }
  void move_to(double t) {
    if (velocity_.empty()) return;
    const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
    for (std::size_t k = 0; k < y_.size(); ++k) y_[k] = start_[k] + (target_[k] - start_[k]) * s;
  }
  void end_motion() {
    y_ = target_;
    velocity_.clear();
  }
  double displacement_since_mark() const {
    double d = 0.0;
    for (std::size_t k = 0; k < y_.size(); ++k) d = std::max(d, std::abs(y_[k] - marked_[k]));
    return d;
  }
  void mark() { marked_ = y_; }

  // Checkpoint: the planes, their motion and the rebuild mark (none or two of each).
  void write(StateWriter& w) const {
    for (const auto* v : {&y_, &start_, &target_, &velocity_, &marked_}) w.put_doubles(*v);
    w.put_f64(t0_);
    w.put_f64(duration_);
  }
  void read(StateReader& r) {
    DiePlanes d;
    d.y_ = r.get_doubles("dies.y");
    if (!d.y_.empty() && d.y_.size() != 2) r.fail("dies.y must hold 0 or 2 planes");
    d.start_ = r.get_doubles("dies.start", d.y_.size());
    d.target_ = r.get_doubles("dies.target", d.y_.size());
    d.velocity_ = r.get_doubles("dies.velocity");
    if (!d.velocity_.empty() && d.velocity_.size() != d.y_.size())
      r.fail("dies.velocity must be empty or one per plane");
    d.marked_ = r.get_doubles("dies.marked", d.y_.size());
    d.t0_ = r.get_f64("dies.t0");
    d.duration_ = r.get_f64("dies.duration");
    *this = std::move(d);
  }

 private:
  std::vector<double> y_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 1.0;
};

}  // namespace mushy::dem
