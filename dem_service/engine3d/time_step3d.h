#pragma once
// The critical time step of the 3D engine (common/critical_step.h), its ω bounded for
// spheroids.
#include "dem_service/common/critical_step.h"
#include "dem_service/particles/particles3d.h"

namespace mushy::dem3d {

// ω² = 2k max_i (1/m_i + R_i²/I_min,i): one spring of the stiffer kind between two equal
// worst-case grains, every lever arm taken as the bounding radius R and every rotation about
// the grain's softest principal axis (an upper bound). Several contacts at once stiffen the
// system further: the case's safety factor covers that.
dem::CriticalStep critical_time_step_3d(const Particles3D& p, double spring_stiffness,
                                        double damping_ratio);

}  // namespace mushy::dem3d
