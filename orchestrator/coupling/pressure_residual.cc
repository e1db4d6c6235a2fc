#include "orchestrator/coupling/pressure_residual.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace mushy::orchestrator {

double PressureResidual::relative() const {
  if (taken > 0.0) return difference / taken;
  return difference > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

bool PressureResidual::within(double abs_tolerance, double rel_tolerance) const {
  return difference <= abs_tolerance + rel_tolerance * taken;
}

PressureResidual pressure_residual(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.empty())
    throw std::invalid_argument("pressure_residual: " + std::to_string(x.size()) +
                                " pressures taken for " + std::to_string(y.size()) + " returned");
  PressureResidual r;
  for (std::size_t i = 0; i < x.size(); ++i) {
    // A NaN would fall out of std::max and read as converged.
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("pressure_residual: pressure " + std::to_string(i) +
                                  " is not finite (taken " + std::to_string(x[i]) +
                                  " Pa, returned " + std::to_string(y[i]) + " Pa)");
    r.difference = std::max(r.difference, std::abs(y[i] - x[i]));
    r.taken = std::max(r.taken, std::abs(x[i]));
  }
  return r;
}

}  // namespace mushy::orchestrator
