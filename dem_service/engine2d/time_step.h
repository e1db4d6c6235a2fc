#pragma once
// The critical time step of the 2D engine (common/critical_step.h), its ω bounded for ellipses.
#include "dem_service/common/critical_step.h"
#include "dem_service/particles/particles.h"

namespace mushy::dem {

// ω² = k (1/m_i + 1/m_j + a_i²/I_i + a_j²/I_j) for the most compliant-to-load pair: one spring
// of the stiffer kind (normal or tangential, per element), every lever arm taken as the major
// semi-axis (an upper bound). A grain with several contacts at once sees a stiffer system:
// that is what the case's safety factor covers.
CriticalStep critical_time_step(const Particles& p, double spring_stiffness, double damping_ratio);

}  // namespace mushy::dem
