#pragma once
// How far the DEM's answer y is from the pressure x the FEM took in one iterate of a two-way
// increment, measured against x itself: the pressure the capsule actually carries (the DEM's
// net pressure is a small difference of two large parts, contacts and liquid, and a measure
// relative to the parts would call a 25 % error of the net pressure converged).
#include <vector>

namespace mushy::orchestrator {

struct PressureResidual {
  double difference = 0.0;  // Pa, max_s |y_s − x_s|
  double taken = 0.0;       // Pa, max_s |x_s|

  // difference / taken (0 when both are 0, +inf when only the difference is not).
  double relative() const;
  // Converged: difference <= abs_tolerance + rel_tolerance × taken.
  bool within(double abs_tolerance, double rel_tolerance) const;
};

// x: what the FEM took, y: what the DEM returned (same size, one value or one per segment).
PressureResidual pressure_residual(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace mushy::orchestrator
