#pragma once
// What both engines and every scene report alike: a numerical failure and progress.
#include <functional>
#include <stdexcept>
#include <string>

namespace mushy::dem {

// A numerical failure (NaN, overlap past the limit, a step over the critical one): the run
// must stop, not carry on. The message names the grain, the step and the time.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Progress of a long call: what it is doing and the fraction done.
using ProgressFn = std::function<void(const std::string& activity, double fraction)>;

}  // namespace mushy::dem
