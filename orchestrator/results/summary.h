// A plain-text summary of a results file: the run, the packing, A / A cropped / C / mean
// interface pressure at every `every` of reduction (linear interpolation between increments,
// up to the final reduction), the inertial number and energy ratio at the end and at their
// largest with whether the run stayed quasi-static, with liquid cells a second such table
// (billet volume ratio, active cells, mean pressure), with a capsule its FEM (die angle, peak die
// load, final magnet pressure, remeshes, worst mesh quality, meshes stored), the final distribution
// of A (top row first) and the wall-time split.
#pragma once

#include <filesystem>

namespace mushy::results {

// every: the reduction step of the table, a fraction in (0, 1] (0.05 = every 5 %).
void write_summary(const std::filesystem::path& h5, const std::filesystem::path& txt,
                   double every = 0.05);

}  // namespace mushy::results
