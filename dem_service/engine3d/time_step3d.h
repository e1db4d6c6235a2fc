#pragma once
// The critical time step of the explicit integration (symplectic Euler: stable for ω Δt < 2 on
// an undamped oscillator; with a dashpot of ratio ζ the bound is (2/ω)(√(1+ζ²) − ζ)), as the
// 2D engine's time_step.h.
#include "dem_service/particles/particles3d.h"

namespace mushy::dem3d {

struct CriticalStep3D {
  double dt = 0.0;     // s
  double omega = 0.0;  // rad/s, the highest contact frequency considered
};

// ω² = 2k max_i (1/m_i + R_i²/I_min,i): one spring of the stiffer kind between two equal
// worst-case grains, every lever arm taken as the bounding radius R and every rotation about
// the grain's softest principal axis (an upper bound). Several contacts at once stiffen the
// system further: the case's safety factor covers that.
CriticalStep3D critical_time_step_3d(const Particles3D& p, double spring_stiffness,
                                     double damping_ratio);

}  // namespace mushy::dem3d
