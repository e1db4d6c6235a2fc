#pragma once
// FIRE (Bitzek et al., PRL 97, 170201, 2006), the packing's relaxer in both engines: damped
// dynamics that steer the velocity toward the force and restart on any uphill step; converges
// to force balance, the only meaning of "stable" for a packing that may have to keep overlaps.
// This is the controller (its step and mixing); each engine sums the powers over its own
// degrees of freedom and mixes them (engine2d/engine.cc, engine3d/engine3d_pack_impl.h).
#include <algorithm>
#include <cmath>

namespace mushy::dem {

// Sums over the grains after a step: P = Σ F·v + T·ω, and the squared norms of v, F, ω, T.
struct FirePowers {
  double power = 0.0, v2 = 0.0, f2 = 0.0, w2 = 0.0, m2 = 0.0;
};

class Fire {
 public:
  // The paper's constants; dt0 the first step, dt_max its cap.
  static constexpr int kDelay = 5;
  static constexpr double kGrow = 1.1, kShrink = 0.5, kAlpha0 = 0.1, kAlphaShrink = 0.99;

  Fire(double dt0, double dt_max) : dt_(dt0), dt_max_(dt_max) {}
  double dt() const { return dt_; }

  // Downhill: mix(keep, sv, sw) sets v ← keep v + sv F and ω ← keep ω + sw T, and after kDelay
  // such steps the step grows and the mixing weakens. Uphill: stop() zeroes v and ω, the step
  // shrinks and the mixing restarts.
  template <class Mix, class Stop>
  void update(const FirePowers& s, Mix&& mix, Stop&& stop) {
    if (s.power > 0.0) {
      const double sv = s.f2 > 0.0 ? alpha_ * std::sqrt(s.v2 / s.f2) : 0.0;
      const double sw = s.m2 > 0.0 ? alpha_ * std::sqrt(s.w2 / s.m2) : 0.0;
      mix(1.0 - alpha_, sv, sw);
      if (++since_uphill_ > kDelay) {
        dt_ = std::min(dt_ * kGrow, dt_max_);
        alpha_ *= kAlphaShrink;
      }
    } else {
      since_uphill_ = 0;
      dt_ *= kShrink;
      alpha_ = kAlpha0;
      stop();
    }
  }

 private:
  double dt_, dt_max_;
  double alpha_ = kAlpha0;
  int since_uphill_ = 0;
};

}  // namespace mushy::dem
