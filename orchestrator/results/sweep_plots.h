// PNG plots of a working-condition sweep (thesis ch. 3, cairo). sweep_factors.png: a column per
// factor, crop loss C [3.1] over the factor's levels above and cropped A [3.3] below, means with
// seed-spread bars, the chosen condition ringed and the cropped-A bound dashed. One-factor
// sweeps show each stage's conditions in its factor's column; grid sweeps the marginal mean at
// each level (over the conditions with that level) over each condition's mean in grey.
// sweep_pareto.png: cropped A against C for every condition, the Pareto front joined and
// labelled, the chosen condition ringed.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/sweep_data.h"

namespace mushy::results {

// Writes sweep_factors.png and sweep_pareto.png into out_dir (created if missing) and returns
// their paths. Throws std::runtime_error naming what is wrong when the sweep has no factors or
// no conditions, a condition's levels do not match the factors, a one-factor stage or the
// chosen index is out of range. Conditions with a NaN mean (no run completed) are left out.
std::vector<std::filesystem::path> write_sweep_plots(const SweepData& d,
                                                     const std::filesystem::path& out_dir);

namespace internal {

// One axes box of a plot, in pixels, and its data ranges. Public for tests.
struct SweepAxes {
  double left = 0, top = 0, right = 1, bottom = 1;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  double px(double x) const { return left + (x - x_lo) / (x_hi - x_lo) * (right - left); }
  double py(double y) const { return bottom - (y - y_lo) / (y_hi - y_lo) * (bottom - top); }
};

// A factor's column of sweep_factors.png: C (in %) above, cropped A below, over its levels at
// `positions` (the levels' leading numbers when every level has one, else 0, 1, 2, ...).
struct SweepFactorAxes {
  SweepAxes crop_loss, alignment;
  std::vector<std::string> levels;
  std::vector<double> positions;
};
std::vector<SweepFactorAxes> sweep_factor_axes(const SweepData& d);
// sweep_pareto.png's axes: x the crop loss C in %, y the cropped A.
SweepAxes sweep_pareto_axes(const SweepData& d);

// The image sizes (pixels): sweep_factors.png widens with the number of factors.
struct SweepImageSize {
  int width = 0, height = 0;
};
SweepImageSize sweep_factors_size(std::size_t factors);

// The colours: factor (or stage) k's points, the ring of the chosen condition, the bound line.
Rgb sweep_factor_colour(std::size_t k);
inline constexpr Rgb kSweepChosenColour{0.86, 0.0, 0.52};
inline constexpr Rgb kSweepBoundColour{0.75, 0.12, 0.12};

}  // namespace internal
}  // namespace mushy::results
