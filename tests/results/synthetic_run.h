// A small made-up run whose every stored value is a known function of the increment k, so tests
// can check what the file holds against the formulas here.
#pragma once

#include <filesystem>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/run_info.h"

namespace mushy::results::testing {

struct SyntheticRun {
  int increments = 6;
  double step = 0.07;                   // reduction per increment
  bool magnet_pressure = true;          // the FEM reports a pressure (from increment 1)
  bool interface_pressure = true;       // the DEM reports a mean interface pressure
  bool distribution_from_start = true;  // false: increment 1 has no distribution
  std::vector<int> frame_increments = {3, 6};
};

inline constexpr double kWidth0 = 10e-3;  // m, the undeformed cavity
inline constexpr double kHeight0 = 8e-3;
inline constexpr int kNodes = 8;
inline constexpr int kGrains = 5;
inline constexpr int kGrid = 4;

inline double reduction(const SyntheticRun& s, int k) {
  return s.step * k;
}
inline double alignment(const SyntheticRun& s, int k) {
  return 0.6 + 0.5 * reduction(s, k);
}
inline double grid_alignment(int k, int row, int col) {
  return 0.5 + 0.01 * (row * kGrid + col) + 0.001 * k;
}
inline double grid_count(int k, int row, int col) {
  return row * kGrid + col + k;
}

RunInfo run_info();
mushy::v1::InterfaceState interface(const SyntheticRun& s, int k);
mushy::v1::DemReport report(const SyntheticRun& s, int k);
mushy::v1::Frame frame(const SyntheticRun& s, int k);
mushy::v1::SetupReply fem_setup(const SyntheticRun& s);
mushy::v1::SetupReply dem_setup(const SyntheticRun& s);
IncrementTimes times(int k);
double grain_angle(int grain, int k);

// Writes setup, increments 1..last (all when last < 0), the frames among them, and status
// "completed" when `complete`.
void write_run(const std::filesystem::path& h5, const SyntheticRun& s, int last = -1,
               bool complete = true);

// A fresh empty directory for one test.
std::filesystem::path scratch_dir(const std::string& name);

}  // namespace mushy::results::testing
