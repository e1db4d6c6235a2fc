// sweep_surface.png of an `optimise` sweep: per factor, the final response surfaces of crop loss
// C [3.1] (above) and cropped A [3.3] (below) along that factor with the others at the optimum,
// mean +- standard error of the fit shaded, every condition's seed mean in grey, the optimum
// with its predicted value's standard error and its location's spread as error bars, the
// cropped-A bound dashed.
#pragma once

#include <filesystem>
#include <optional>

#include "orchestrator/results/sweep_data.h"

namespace mushy::results {

// Writes out_dir/sweep_surface.png when the sweep has an optimum with profiles (else nothing).
std::optional<std::filesystem::path> write_sweep_surface_plot(const SweepData& d,
                                                              const std::filesystem::path& out_dir);

}  // namespace mushy::results
