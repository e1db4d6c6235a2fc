#pragma once
// The contact record every 2D geometry routine returns. Contact laws see only this record,
// never the shapes (so a law works unchanged for discs, ellipses and walls).
#include "support/vec2.h"

namespace mushy::dem {

struct Contact2D {
  bool touching = false;  // overlap > 0
  double overlap = 0.0;   // virtual overlap δ along the normal (> 0 when penetrating, < 0 a gap)
  Vec2 normal;            // unit normal from body 1 into body 2 (pair i,j: i toward j;
                          // wall: from the wall into the grain)
  Vec2 point;             // midpoint of the two surface points on the normal line
  bool converged = true;  // false => the caller counts a failure and may fall back
  int iterations = 0;     // iterations of the method (0 for closed forms)
};

// Stopping rule shared by the iterative methods.
struct GeometryOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;  // on the angle (common normal) or on λ (Perram–Wertheim)
  // Common normal only: secant steps on the alternation's fixed-point residual. Off = the
  // thesis's plain alternation, which converges linearly and often needs > 50 sweeps.
  bool secant_acceleration = true;
};

}  // namespace mushy::dem
