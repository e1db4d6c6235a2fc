#include "orchestrator/scheme/one_way_scheme.h"

namespace mushy::orchestrator {

Increment OneWayScheme::advance(StrokeServices& s, std::uint32_t k) {
  const auto t0 = Clock::now();
  Increment inc;
  s.stage("fem_advance");
  inc.interface = ahead_.valid() ? ahead_.get() : s.fem_advance(k);
  if (settings_.pipeline && k < settings_.increments)
    ahead_ = std::async(std::launch::async, [&s, k] { return s.fem_advance(k + 1); });
  inc.fem_time = seconds_since(t0);
  inc.report = s.dem_advance(k, inc.interface);
  return inc;
}

// A failure while the FEM works ahead: its answer is waited for (and dropped) before the
// services are stopped.
void OneWayScheme::stop() {
  if (ahead_.valid()) ahead_.wait();
}

}  // namespace mushy::orchestrator
