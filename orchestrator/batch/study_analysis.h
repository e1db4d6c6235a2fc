// The numbers of a study out of its runs: per level the mean of every observable over the
// completed seeds and its seed spread, per knob a reference (its most accurate level, or a
// Richardson extrapolation), and every level's and run's error against it.
#pragma once

#include <optional>
#include <vector>

#include "orchestrator/results/run_observables.h"
#include "orchestrator/results/study_data.h"

namespace mushy::batch {

// Richardson extrapolation from three levels h1 (most accurate), h2 = r h1, h3 = r² h1 of a
// method converging as f = f* + C h^p: p = ln((f3 - f2)/(f2 - f1)) / ln r and
// f* = f1 - (f2 - f1)/(r^p - 1). Empty unless the differences are non-zero, of one sign and
// shrinking (monotone convergence) and 0.1 < p < 10.
struct Extrapolation {
  double value = 0, order = 0;
};
std::optional<Extrapolation> richardson(double f1, double f2, double f3, double r);

// f1 - (f2 - f1)/(r^p - 1): the same extrapolation at a known order.
double extrapolate(double f1, double f2, double r, double order);

// The levels' ratio when the last three of `levels` (least to most accurate) are in geometric
// progression (to 1e-6), as h(k) / h(k+1) oriented so that it is > 1; else empty.
std::optional<double> geometric_ratio(const std::vector<double>& values, bool smaller_is_accurate);

// Fills data's levels (means, spreads, errors, costs), knobs (reference, observed order) and
// runs (values, errors) from each run's observables (observed[i] for data.runs[i]; nullopt for
// a run that left no readable results).
void analyse_study(results::StudyData& data,
                   const std::vector<std::optional<results::RunObservables>>& observed);

}  // namespace mushy::batch
