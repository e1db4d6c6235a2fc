#include "dem_service/engine3d/time_step3d.h"

#include <algorithm>
#include <cmath>

namespace mushy::dem3d {

dem::CriticalStep critical_time_step_3d(const Particles3D& p, double k, double zeta) {
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.bounding_radius(i);
    const double i_min = std::min(p.i_axis[i], p.i_perp[i]);
    worst = std::max(worst, 1.0 / p.mass[i] + r * r / i_min);
  }
  return dem::critical_step(k, worst, zeta);
}

}  // namespace mushy::dem3d
