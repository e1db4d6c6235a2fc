#include "proto/wire/progress.h"

#include <algorithm>
#include <cmath>

namespace mushy::wire {

namespace {
double clamp_fraction(double fraction) {
  if (std::isnan(fraction)) return 0.0;
  return std::clamp(fraction, 0.0, 1.0);
}
}  // namespace

void Progress::set(std::string activity, double fraction) {
  std::lock_guard lock(mutex_);
  state_.activity = std::move(activity);
  state_.fraction = clamp_fraction(fraction);
}

void Progress::set_activity(std::string activity) {
  std::lock_guard lock(mutex_);
  state_.activity = std::move(activity);
}

void Progress::set_fraction(double fraction) {
  std::lock_guard lock(mutex_);
  state_.fraction = clamp_fraction(fraction);
}

void Progress::reset() {
  std::lock_guard lock(mutex_);
  state_ = Snapshot{};
}

Progress::Snapshot Progress::snapshot() const {
  std::lock_guard lock(mutex_);
  return state_;
}

}  // namespace mushy::wire
