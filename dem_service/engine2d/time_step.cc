#include "dem_service/engine2d/time_step.h"

#include <algorithm>

namespace mushy::dem {

CriticalStep critical_time_step(const Particles& p, double k, double zeta) {
  double worst = 0.0;  // max over grains of 1/m + a²/I
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, 1.0 / p.mass[i] + p.a[i] * p.a[i] / p.inertia[i]);
  return critical_step(k, worst, zeta);
}

}  // namespace mushy::dem
