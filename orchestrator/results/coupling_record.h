// What the orchestrator's two-way coupling did in one increment, as stored in the results file
// (/metrics coupling_* and /coupling, docs/results_layout.md).
#pragma once

#include <cstdint>
#include <vector>

namespace mushy::results {

// Two-way coupling of one increment (absent for one-way / replay / none / fem-only runs).
struct CouplingRecord {
  std::uint32_t iterations = 0;      // iterates (FEM+DEM exchanges) this increment took
  double pressure_residual = 0.0;    // final: max_s |p_dem - p_fem| / max_s |p_fem|
  double displacement_change = 0.0;  // final: max node move between the last two iterates / h0
  bool converged = true;
  std::vector<double> pressure;  // Pa, what the FEM took (1 value = mean, or per segment)
  struct Iterate {               // NaN where not measured
    double pressure_residual, displacement_change;
    double pressure_difference;  // Pa, max_s |p_dem - p_fem|
  };
  std::vector<Iterate> history;  // one per iterate, in order
};

}  // namespace mushy::results
