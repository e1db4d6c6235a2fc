#pragma once
// packing.method = quench, both engines: the thesis's relaxation (spec sections 3 and 5),
// plain dynamics with the cavity fixed and all velocities zeroed every packing.quench_interval
// steps, until the largest net force is below packing.force_tolerance.
#include <cstdint>

namespace mushy::dem {

// step() takes one step; residual() checks the state is finite and returns the largest net
// force over k b; stop() zeroes the velocities. Returns the steps taken.
template <class Step, class Residual, class Stop>
std::uint64_t relax_quenching(std::uint32_t interval, double tolerance, std::uint64_t max_steps,
                              Step&& step, Residual&& residual_of, Stop&& stop, double& residual) {
  std::uint64_t n = 0;
  while (n < max_steps) {
    step();
    ++n;
    if (n % interval == 0) {
      residual = residual_of();
      if (residual < tolerance) break;
      stop();
    }
  }
  return n;
}

}  // namespace mushy::dem
