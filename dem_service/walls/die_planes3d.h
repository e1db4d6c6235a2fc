#pragma once
// The two flat dies as planes z = const: the lower one pushes up (normal +z), the upper one
// down (normal −z). Each moves linearly in time within an advance, as the 2D dies do.
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/state/state_file.h"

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

  // Checkpoint (state_file.h): the planes, the motion under way (if any) and the rebuild mark.
  // read() checks the sizes (none or two planes) and replaces *this only when all is read.
  void write(dem::StateWriter& w) const {
    for (const auto* v : {&z_, &start_, &target_, &velocity_, &marked_}) w.put_doubles(*v);
    w.put_f64(t0_);
    w.put_f64(duration_);
  }
  void read(dem::StateReader& r) {
    DiePlanes3D d;
    d.z_ = r.get_doubles("dies.z");
    if (!d.z_.empty() && d.z_.size() != 2)
      r.fail("dies.z holds " + std::to_string(d.z_.size()) + " planes: must be 0 or 2");
    d.start_ = r.get_doubles("dies.start", d.z_.size());
    d.target_ = r.get_doubles("dies.target", d.z_.size());
    d.velocity_ = r.get_doubles("dies.velocity");
    if (!d.velocity_.empty() && d.velocity_.size() != d.z_.size())
      r.fail("dies.velocity must be empty or one per plane");
    d.marked_ = r.get_doubles("dies.marked", d.z_.size());
    d.t0_ = r.get_f64("dies.t0");
    d.duration_ = r.get_f64("dies.duration");
    if (d.z_.size() == 2 && !(d.z_[1] > d.z_[0]))
      r.fail("dies.z: the upper die must be above the lower one");
    if (!d.velocity_.empty() && !(d.duration_ > 0.0))
      r.fail("dies.duration must be positive while the dies move");
    *this = std::move(d);
  }

 private:
  std::vector<double> z_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 1.0;
};

}  // namespace mushy::dem3d
