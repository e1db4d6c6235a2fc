#include "orchestrator/coupling/aitken_relaxation.h"

#include <cmath>

namespace mushy::orchestrator {

std::vector<double> AitkenRelaxation::next(const std::vector<double>& x,
                                           const std::vector<double>& y) {
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = y[i] - x[i];
  if (previous_.empty()) {
    omega_ = first_;
  } else {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double d = r[i] - previous_[i];
      num += previous_[i] * d;
      den += d * d;
    }
    // A zero change of residual leaves nothing to learn from: keep the last factor.
    if (den > 0.0 && std::isfinite(num / den)) omega_ = -omega_ * num / den;
  }
  previous_ = r;
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] + omega_ * r[i];
  return out;
}

}  // namespace mushy::orchestrator
