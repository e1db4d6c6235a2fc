// The colour map of the grain snapshots: viridis-like, perceptually ordered, from dark purple
// (0) through teal to yellow (1). Public so tests and other plots can use the same colours.
#pragma once

namespace mushy::results {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
};

// t is clamped to [0, 1]; NaN maps to grey.
Rgb viridis(double t);

}  // namespace mushy::results
