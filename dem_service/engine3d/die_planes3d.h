#pragma once
// The two flat dies as planes z = const: the lower one pushes up (normal +z), the upper one
// down (normal −z). Each moves linearly in time within an advance, as the 2D dies do.
#include <algorithm>
#include <cmath>
#include <vector>

#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

class DiePlanes3D {
 public:
  DiePlanes3D() = default;
  DiePlanes3D(double lower, double upper)
      : z_{lower, upper}, start_(z_), target_(z_), marked_(z_) {}

  bool empty() const { return z_.empty(); }
  std::size_t size() const { return z_.size(); }
  Vec3 point(std::size_t k) const { return {0.0, 0.0, z_[k]}; }
  Vec3 inward_normal(std::size_t k) const { return {0.0, 0.0, k == 0 ? 1.0 : -1.0}; }
  Vec3 velocity(std::size_t k) const { return {0.0, 0.0, velocity_.empty() ? 0.0 : velocity_[k]}; }
  double lower() const { return z_[0]; }
  double upper() const { return z_[1]; }

  void begin_motion(double lower, double upper, double t0, double duration) {
    start_ = z_;
    target_ = {lower, upper};
    t0_ = t0;
    duration_ = duration;
    velocity_ = {(lower - z_[0]) / duration, (upper - z_[1]) / duration};
  }
  void move_to(double t) {
    if (velocity_.empty()) return;
    const double s = std::clamp((t - t0_) / duration_, 0.0, 1.0);
    for (std::size_t k = 0; k < z_.size(); ++k) z_[k] = start_[k] + (target_[k] - start_[k]) * s;
  }
  void end_motion() {
    if (velocity_.empty()) return;
    z_ = target_;
    velocity_.clear();
  }
  double displacement_since_mark() const {
    double d = 0.0;
    for (std::size_t k = 0; k < z_.size(); ++k) d = std::max(d, std::abs(z_[k] - marked_[k]));
    return d;
  }
  void mark() { marked_ = z_; }

 private:
  std::vector<double> z_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 1.0;
};

}  // namespace mushy::dem3d
