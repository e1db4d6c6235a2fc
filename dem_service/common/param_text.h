#pragma once
// The DEM's parameter text in one place: the canonical text of a value (support/param_text.h,
// checkpoints and the setup echo compare it exactly), the short text of a value in a message,
// and the check that throws one.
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

// Throws std::invalid_argument(message) unless ok (parameter validation).
inline void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

}  // namespace mushy::dem
