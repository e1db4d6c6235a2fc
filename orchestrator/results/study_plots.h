// PNG plots of a speed-against-accuracy study (cairo): study_error.png, the error of the
// degree of alignment A against the CPU time of a run, log-log, a line per knob over its levels
// with the seed spread shaded below; and study_alignment.png, the A–reduction curves of every
// level over each knob's reference.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/study_data.h"

namespace mushy::results {

// Writes study_error.png and study_alignment.png into out_dir (created if missing) and returns
// their paths. Throws std::runtime_error naming what is missing when the study has no knobs or
// levels, a knob level index is out of range, or a level or knob reference has no "alignment"
// observable. StudyData::reductions are fractions (0.05 = 5 %), as in the results file.
std::vector<std::filesystem::path> write_study_plots(const StudyData& d,
                                                     const std::filesystem::path& out_dir);

namespace internal {

// The axes of study_error.png in log10 units: x of the CPU time (s), y of the error. It draws
// with the default PlotCanvas margins at kPlotWidth × kPlotHeight. Public for tests.
struct StudyErrorAxes {
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
};
StudyErrorAxes study_error_axes(const StudyData& d);

// The colours: knob k's (its lines and markers), the shade of its level j of n (least to most
// accurate, light to dark), its reference curve's, and the opacity of its seed-spread band.
Rgb study_knob_colour(std::size_t k);
Rgb study_level_colour(std::size_t k, std::size_t j, std::size_t n);
Rgb study_reference_colour(std::size_t k);
inline constexpr double kStudyBandAlpha = 0.16;

}  // namespace internal
}  // namespace mushy::results
