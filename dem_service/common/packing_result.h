#pragma once
// What a packing reports, both engines (the 3D one adds its lattice and geometry counters).
#include <cstdint>

#include "dem_service/common/measures.h"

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

  // The relaxed state: its measures, and whether the residual met packing.force_tolerance.
  void set_packed(const Measures& m, double residual, double tolerance) {
    residual_force = residual;
    converged = residual < tolerance;
    max_overlap = m.max_overlap;
    mean_overlap = m.mean_overlap;
    solid_fraction = m.solid_fraction;
    alignment = m.alignment;
  }
};

}  // namespace mushy::dem
