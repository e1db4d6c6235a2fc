#include "orchestrator/coupling/constant_relaxation.h"

namespace mushy::orchestrator {

std::vector<double> ConstantRelaxation::next(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] + omega_ * (y[i] - x[i]);
  return out;
}

}  // namespace mushy::orchestrator
