// The `optimise` strategy of `mushy sweep`: a model-based search for the working condition of
// least crop loss C [3.1] whose cropped alignment A [3.3] reaches a bound, over continuous factors
// coded to [-1, 1]. Each condition is run at every seed (replicated points), so the fits see the
// seed noise. The search:
//  1. a face-centred central composite design (2^d corners, 2d face centres, the centre; five
//     levels in one factor), which determines a quadratic in every factor and their interactions;
//  2. one condition per round, the largest constrained expected improvement (Schonlau, Welch &
//     Jones 1998; Gardner et al. 2014): EI of C under its quadratic surface's mean and standard
//     error, times the probability that the A surface reaches the bound;
//  3. last, a confirmation condition at the optimum the surfaces predict.
// The optimum reported is that of the final fit, with the standard errors of its predicted C and
// A and the spread of its location over draws of the surfaces' coefficients (their sampling
// distribution), so a flat objective says so. Ask/tell: the caller runs the conditions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "orchestrator/batch/response_surface.h"

namespace mushy::batch {

struct OptimiserSettings {
  std::size_t dimension = 1;
  std::size_t budget = 0;  // conditions in all, design and confirmation included; 0: design + 5
  std::optional<double> min_cropped_alignment;
  uint64_t seed = 1;  // of the coefficient draws (same seed, same result)
  std::size_t draws = 400;
};

struct Optimum {
  // Per factor; spread: std over coefficient draws, with the candidates' step's quantisation.
  std::vector<double> coded, coded_spread;
  double crop_loss = 0, crop_loss_se = 0;
  double cropped_alignment = 0, cropped_alignment_se = 0;
  bool meets_bound = true;  // false: no point reaches the bound; the best aligned is given
  double crop_loss_residual_std = 0, crop_loss_pure_error_std = 0;
  double cropped_alignment_residual_std = 0, cropped_alignment_pure_error_std = 0;
  std::size_t points = 0, observations = 0;
};

class SurfaceOptimiser {
 public:
  // Throws std::invalid_argument for a dimension of 0 or over 6, or a budget below the design's
  // size plus one.
  explicit SurfaceOptimiser(OptimiserSettings s);

  static std::size_t design_size(std::size_t dimension);
  std::size_t budget() const { return s_.budget; }

  // The next conditions (coded), the whole design first, then one per call; empty when the
  // budget is spent. Every point asked is told before the next ask.
  std::vector<std::vector<double>> ask();
  bool confirming() const { return confirming_; }  // the last ask was the confirmation
  // A point's completed seeds (none: a failed condition, left out of the fits). A point told
  // again adds nothing (the same seeds give the same values).
  void tell(const std::vector<double>& coded, const std::vector<double>& crop_loss,
            const std::vector<double>& cropped_alignment);

  // The final fit's optimum; empty while the completed points cannot determine a quadratic.
  std::optional<Optimum> optimum() const;

  // The final fits along one factor (coded, `points` from -1 to 1), the others at `at`: their
  // means and standard errors, for the plot of the surfaces through the optimum.
  struct Profile {
    std::vector<double> coded, crop_loss, crop_loss_se, cropped_alignment, cropped_alignment_se;
  };
  std::optional<Profile> profile(const std::vector<double>& at, std::size_t factor,
                                 std::size_t points = 101) const;

 private:
  struct Fits {
    QuadraticSurface c, a;
  };
  std::optional<Fits> fit() const;
  bool feasible_mean(const Fits& f, const std::vector<double>& x) const;
  std::vector<double> predicted_optimum(const Fits& f) const;

  OptimiserSettings s_;
  std::vector<std::vector<double>> lattice_;  // the candidates
  std::vector<std::vector<double>> told_;     // points told
  std::vector<std::vector<double>> rows_;     // one per seed
  std::vector<double> c_, a_;
  std::size_t asked_ = 0;
  bool confirming_ = false;
};

}  // namespace mushy::batch
