// The colour maps of the snapshots. viridis: perceptually ordered, from dark purple (0) through
// teal to yellow (1), for |sin φ| and one-signed pressures. cool_warm: diverging (Moreland's
// cool-warm), blue (0) through light grey (0.5) to red (1), for pressures of both signs. Public so
// tests and other plots can use the same colours.
#pragma once

namespace mushy::results {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
};

// t is clamped to [0, 1]; NaN maps to grey.
Rgb viridis(double t);
Rgb cool_warm(double t);

}  // namespace mushy::results
