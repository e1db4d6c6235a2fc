#pragma once
// The safeguarded Newton iteration on the Perram–Wertheim contact function, shared by the
// ellipse (2D) and spheroid (3D) pairs; only the per-λ evaluation of the pencil differs.
// J. W. Perram, M. S. Wertheim, "Statistical mechanics of hard ellipsoids. I. Overlap algorithm
// and the contact function", J. Comput. Phys. 58 (1985) 409-416: F(λ) = λ(1−λ) g(λ) with
// g = rᵀC(λ)⁻¹r, C(λ) = (1−λ) M_i⁻¹ + λ M_j⁻¹; F is concave on [0, 1], so its maximiser is
// bracketed by the sign of F'.
#include <cmath>

#include "dem_service/shapes/2d/contact2d.h"  // GeometryOptions

namespace mushy::dem {

// g = rᵀC(λ)⁻¹r and its first two λ-derivatives at one λ.
struct PwPencilValues {
  double g = 0.0;
  double g1 = 0.0;  // dg/dλ
  double g2 = 0.0;  // d²g/dλ²
};

struct PwNewtonResult {
  double lambda = 0.0;     // the maximiser (the last iterate)
  bool converged = false;  // a step or the bracket fell below opt.tolerance
  // The last Newton step was accepted as converged: λ is that step from the last evaluated λ,
  // not evaluated itself (otherwise λ is where the next evaluation would be).
  bool newton_accepted = false;
  int iterations = 0;
};

// Maximises F on (0, 1) from `lambda` by Newton on F' = 0, kept inside the bracket [lo, hi]
// that the sign of F' narrows, with bisection when F'' >= 0 or a step would leave it.
// eval(λ) returns the PwPencilValues at λ; it is called once per iteration, at the iterate.
template <class Eval>
PwNewtonResult maximise_perram_wertheim(double lambda, const GeometryOptions& opt, Eval&& eval) {
  PwNewtonResult out;
  double lo = 0.0, hi = 1.0;
  while (out.iterations < opt.max_iterations) {
    ++out.iterations;
    const PwPencilValues v = eval(lambda);
    const double l1 = lambda * (1.0 - lambda);
    const double f1 = (1.0 - 2.0 * lambda) * v.g + l1 * v.g1;                      // F'(λ)
    const double f2 = -2.0 * v.g + 2.0 * (1.0 - 2.0 * lambda) * v.g1 + l1 * v.g2;  // F''(λ)
    if (f1 > 0.0) {
      lo = lambda;
    } else {
      hi = lambda;
    }
    double next = f2 < 0.0 ? lambda - f1 / f2 : 0.5 * (lo + hi);
    // A Newton step below the tolerance has converged, even if it rounds onto the bracket's
    // end (as it does from a warm start that is already the answer): accept it before the
    // safeguard.
    if (f2 < 0.0 && std::abs(next - lambda) < opt.tolerance) {
      out.lambda = next;
      out.converged = true;
      out.newton_accepted = true;
      return out;
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // safeguard: stay in the bracket
    const double step = next - lambda;
    lambda = next;
    if (std::abs(step) < opt.tolerance || hi - lo < opt.tolerance) {
      out.converged = true;
      break;
    }
  }
  out.lambda = lambda;
  return out;
}

// A warm λ from the pair's last contact is used if it lies strictly inside (0, 1).
inline bool usable_warm_lambda(const double* warm_lambda) {
  return warm_lambda && std::isfinite(*warm_lambda) && *warm_lambda > 0.0 && *warm_lambda < 1.0;
}

}  // namespace mushy::dem
