#pragma once
// The DEM's parameter text in one place: the canonical text of a value (support/param_text.h,
// checkpoints and the setup echo compare it exactly), the short text of a value in a message,
// and the check that throws one.
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "support/param_text.h"

namespace mushy::dem {

// A value in an error message: 6 significant digits, float noise would distract.
inline std::string message_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// x <= bound up to 4 ulps: a case's percentage n % is read as n × 0.01, an ulp or two above the
// literal n / 100 (95 % is 0.9500000000000001), and the schema's range is read the same way;
// the engines' bounds, written as literals, must accept what the schema accepts.
inline bool at_most(double x, double bound) {
  return x <= bound * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
}

// Throws std::invalid_argument(message) unless ok (parameter validation).
inline void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace mushy::dem
