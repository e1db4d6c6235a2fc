// A small made-up run whose every stored value is a known function of the increment k, so tests
// can check what the file holds against the formulas here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/coupling_record.h"
#include "orchestrator/results/results_writer.h"
#include "orchestrator/results/run_info.h"

namespace mushy::results::testing {

struct SyntheticRun {
  int increments = 6;
  double step = 0.07;                   // reduction per increment
  bool magnet_pressure = true;          // the FEM reports a pressure (from increment 1)
  bool interface_pressure = true;       // the DEM reports a mean interface pressure
  bool distribution_from_start = true;  // false: increment 1 has no distribution
  std::vector<int> frame_increments = {3, 6};
  // A billet upset between two flat dies (mode "none"): empty FEM setup, InterfaceStates with
  // the die positions only, kBilletGrains discs, liquid cells in the frames and DEM reports.
  bool billet = false;
  bool liquid_frames = true;    // billet: the frames carry liquid cells
  int liquid_from = 1;          // billet: first increment whose DemReport has liquid
  double pressure_offset = -1;  // billet: cell c has pressure 1e5 (k + 1) (c + offset)
  // A mesh backend (dealii-like): a capsule wall of kWall around the cavity, the dies on its
  // outside, a FemMesh of the half x >= 0 at setup and at mesh_increments, a die load, and a
  // remesh (a finer mesh, generation 1) at increment remesh_at.
  bool fem_mesh = false;
  std::vector<int> mesh_increments = {3, 6};
  int remesh_at = 4;
  double die_angle = 0;  // rad, every InterfaceState's (any backend)
  // Two-way coupling: a CouplingRecord (coupling_record) at every increment but the uncoupled
  // ones, with coupling_width pressure values; not converged at the increments in not_converged.
  bool coupling = false;
  int coupling_width = 1;
  std::vector<int> uncoupled = {3};
  std::vector<int> not_converged = {4};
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

// The billet: discs of one radius at fixed points, squeezed about y = kBilletMid (upper die
// kBilletMid + (1 - r) kBilletHalf, lower die kBilletMid - (1 - r) kBilletHalf). Five
// cells: four around grain 4 (two interior, two free surface) and one exterior (1, 5, 2).
inline constexpr int kBilletGrains = 6;
inline constexpr double kBilletRadius = 0.5e-3;
inline constexpr double kBilletMid = 3e-3, kBilletHalf = 3e-3;
inline constexpr int kLiquidCells = 5;
inline constexpr uint32_t kCellVertices[kLiquidCells][3] = {
    {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {1, 5, 2}};
inline constexpr uint32_t kCellStatus[kLiquidCells] = {0, 0, 1, 1, 3};
inline constexpr double kExteriorPressure = 5e7;  // far off the scale if it were drawn

inline double upper_die(const SyntheticRun& s, int k) {
  return kBilletMid + (1 - reduction(s, k)) * kBilletHalf;
}
inline double lower_die(const SyntheticRun& s, int k) {
  return kBilletMid - (1 - reduction(s, k)) * kBilletHalf;
}
inline double cell_pressure(const SyntheticRun& s, int cell, int k) {
  return cell == 4 ? kExteriorPressure : 1e5 * (k + 1) * (cell + s.pressure_offset);
}
inline double cell_solid_fraction(int cell, int k) {
  return 0.5 + 0.1 * cell + 0.001 * k;
}
inline double billet_volume(int k) {
  return 4e-8 * (1 - 0.01 * k);
}

// The mesh runs (fem_mesh): wall thickness at 0 % and the known cell fields of cell c.
inline constexpr double kWall = 1e-3;
inline int mesh_generation(const SyntheticRun& s, int k) {
  return k >= s.remesh_at ? 1 : 0;
}
inline double mesh_strain(const SyntheticRun& s, int k, int cell) {
  return reduction(s, k) * (1 + 0.25 * (cell % 5));
}
inline double mesh_strain_rate(int k, int cell) {
  return 0.5 + 0.01 * cell + 0.001 * k;
}
inline double mesh_flow_stress(int k, int cell) {
  return 1e8 + 1e5 * cell + 1e6 * k;
}
inline double mesh_mean_stress(int k, int cell) {
  return -1e6 * (k + 1) - 1e4 * cell;
}
inline double die_load(int k) {  // N, from increment 1; peak 16 kN at k = 4
  return 1e3 * k * (8 - k);
}
inline double mesh_quality(const SyntheticRun& s, int k) {  // worst 0.85 at k = 3
  return k < s.remesh_at ? 1 - 0.05 * k : 1 - 0.04 * (k - s.remesh_at + 1);
}
// The die gap closes by the capsule height times the reduction.
inline double die_stroke(const SyntheticRun& s, int k) {
  return (kHeight0 + 2 * kWall) * reduction(s, k);
}

// Coupling: increment k takes 1 + k % 3 iterates; iterate i (1-based) has pressure residual
// 1e-2 k / 10^(i-1) (1e4 k / 10^(i-1) Pa) and displacement change 1e-3 k / i (NaN at i = 1:
// nothing to compare with);
// the final values are those of the last iterate; pressure value j is coupling_pressure(k, j).
inline double coupling_pressure(int k, int j) {
  return 1e6 * k + 1e4 * j;
}
inline uint32_t coupling_iterations(int k) {
  return 1 + k % 3;
}
double coupling_residual(int k, int iterate);
double coupling_change(int k, int iterate);
double coupling_difference(int k, int iterate);  // Pa
// The record of increment k; none when the run has no coupling or k is uncoupled.
std::optional<CouplingRecord> coupling_record(const SyntheticRun& s, int k);

RunInfo run_info();
// The mesh of a mesh run at increment k (whether or not the state carries it then).
mushy::v1::FemMesh mesh(const SyntheticRun& s, int k);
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
// What write_run does for increments from..to: append_increment (with the coupling record) and
// the frames among them.
void write_increments(ResultsWriter& w, const SyntheticRun& s, int from, int to);

// A fresh empty directory for one test.
std::filesystem::path scratch_dir(const std::string& name);

}  // namespace mushy::results::testing
