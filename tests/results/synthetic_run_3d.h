// A small made-up axisymmetric (3D) run: spheroids and spheres at fixed points, four of them cut
// by the section plane y = 0, one spheroid off it by more than its size, four small spheres off
// the plane carrying tetrahedral liquid cells, one of which the plane cuts in a known square.
#pragma once

#include <array>
#include <filesystem>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {

struct Grain3d {
  std::array<double, 3> centre;  // m
  std::array<double, 3> axis;    // unit symmetry axis
  double a, b;                   // m
};

inline constexpr int kGrains3d = 9;
inline constexpr int kOffPlaneGrain = 4;  // |y| = 3 mm > a = 1 mm
const std::array<Grain3d, kGrains3d>& grains_3d();
// |sin φ| of grain i: sqrt(1 − n_z²) (computed here independently of the library).
double sin_phi_3d_of(int grain);

// The tetrahedra of the liquid frames: cell 0 (interior) is cut by y = 0 in the square
// x in [-0.5, 0.5] mm, z in [2, 3] mm; cell 1 (free surface) only touches the plane in an edge;
// cell 2 is exterior.
inline constexpr int kTets = 3;
inline constexpr uint32_t kTetVertices[kTets][4] = {{5, 6, 7, 8}, {0, 2, 4, 1}, {5, 6, 8, 3}};
inline constexpr uint32_t kTetStatus[kTets] = {0, 1, 3};
inline double tet_pressure(int cell, int k) {
  return 2e5 * (cell + 1) + 1e4 * k;
}

// The 3D run: SyntheticRun{fem_mesh = true} for the capsule; increments 1..3, frames at 0
// (setup), 2 and 3 (3 with liquid tetrahedra); the distribution carries a solid fraction from
// increment 2 on.
SyntheticRun run_3d();
inline constexpr int kIncrements3d = 3;
inline double grid_solid_fraction(int k, int row, int col) {
  return 0.6 + 0.01 * (row * kGrid + col) + 0.001 * k;
}
// with_quaternion / with_axis: which orientation fields the frame carries (at least one).
mushy::v1::Frame frame_3d(int k, bool liquid, bool with_quaternion = true, bool with_axis = true);
mushy::v1::DemReport report_3d(int k);
void write_run_3d(const std::filesystem::path& h5);

}  // namespace mushy::results::testing
