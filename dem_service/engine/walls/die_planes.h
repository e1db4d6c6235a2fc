#pragma once
// Flat rigid dies as planes y = const (a billet upset directly between them, no capsule): the
// lower die pushes up (normal +y), the upper die down (normal −y). Each moves linearly in time
// between increments, as the interface polygon does.
#include <algorithm>
#include <cmath>
#include <vector>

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

 private:
  std::vector<double> y_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 1.0;
};

}  // namespace mushy::dem
