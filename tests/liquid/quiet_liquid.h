#pragma once
// The liquid of the cell tests, 2D and 3D: the thesis's per-step reading (pressure_time = 0)
// unless a test says otherwise, so one update is one step of [5.1]-[5.3] / [6.1]-[6.3] whatever dt;
// the thesis's viscosity and density (models.md section 8).
#include "dem_service/liquid/cells/liquid_parameters.h"

namespace mushy::dem::liquid {

inline LiquidParameters quiet() {
  LiquidParameters p;
  p.pressure_time = 0.0;
  p.viscosity = 8e-3;
  p.density = 6900;
  return p;
}

}  // namespace mushy::dem::liquid
