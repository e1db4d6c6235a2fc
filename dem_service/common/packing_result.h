#pragma once
// What a packing reports, both engines (the 3D one adds its lattice and geometry counters).
#include <cstdint>

namespace mushy::dem {

struct PackingResult {
  std::uint64_t steps = 0;
  double wall_time = 0.0;
  double max_overlap = 0.0;     // after relaxation, fraction of the minor semi-axis b
  double mean_overlap = 0.0;    // over touching pairs
  double residual_force = 0.0;  // max |F| / (k b)
  double solid_fraction = 0.0;
  double alignment = 0.0;
  bool converged = false;
  double minor_semi_axis = 0.0;  // r (m)
  double time_step = 0.0;
  double critical_time_step = 0.0;
};

}  // namespace mushy::dem
