// What a study compares of one run: its results.h5 read as observables, each a curve over the
// reduction (sampled at given reductions) and its value(s) at the end.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace mushy::results {

struct Observable {
  std::string name;           // the /metrics series ("alignment") or grid ("alignment_grid")
  std::string unit;           // "", "Pa", "N", "m^3"
  std::vector<double> curve;  // at the reductions asked for; NaN beyond the run's last one
  std::vector<double> end;    // the last increment's value: 1, or nx*ny cells for a grid
};

struct RunObservables {
  std::string status;  // the file's status attribute: "completed", "running", "failed: ..."
  uint64_t seed = 0;
  uint64_t increments = 0;
  double final_reduction = 0;  // reached
  double dem_steps = 0;        // summed over the stroke's increments (the packing not counted)
  double peak_die_load = 0;    // N, the largest die load over the increments (NaN when none)
  // In a fixed order: alignment, alignment_cropped, crop_loss, mean_interface_pressure,
  // magnet_pressure, die_load, liquid_volume, liquid_mean_pressure (curves and ends; NaN where
  // the run has none), alignment_grid and solid_fraction_grid (ends only, empty without
  // /distribution).
  std::vector<Observable> observables;
};

// Reads a results file (throws std::runtime_error naming it when it is not one). Curve values
// are interpolated linearly in /metrics/reduction between increments.
RunObservables read_run_observables(const std::filesystem::path& h5,
                                    const std::vector<double>& reductions);

// Linear interpolation of y(x) at each of at, x increasing; NaN outside [x.front(), x.back()]
// (beyond a tolerance of 1e-9) and where a neighbouring y is NaN.
std::vector<double> sample_curve(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& at);

}  // namespace mushy::results
