#include "dem_service/engine2d/time_step.h"

#include <algorithm>
#include <cmath>

namespace mushy::dem {

CriticalStep critical_time_step(const Particles& p, double k, double zeta) {
  double worst = 0.0;  // max over grains of 1/m + a²/I
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, 1.0 / p.mass[i] + p.a[i] * p.a[i] / p.inertia[i]);
  CriticalStep s;
  s.omega = std::sqrt(k * 2.0 * worst);
  s.dt = s.omega > 0.0 ? 2.0 / s.omega * (std::sqrt(1.0 + zeta * zeta) - zeta) : 0.0;
  return s;
}

}  // namespace mushy::dem
