#include "orchestrator/scheme/explicit_scheme.h"

#include <cmath>

namespace mushy::orchestrator {

std::string ExplicitScheme::resume(StrokeServices& s, const ResumeFrom& from,
                                   const std::vector<v1::InterfaceState>& recorded) {
  std::string note = TwoWayScheme::resume(s, from, recorded);
  pressure_ = returned_;
  return note;
}

Increment ExplicitScheme::advance(StrokeServices& s, std::uint32_t k) {
  Increment inc;
  s.stage("fem_advance (two-way explicit)");
  const auto t = Clock::now();
  inc.interface = s.fem_advance(k, &pressure_);
  inc.fem_time = seconds_since(t);
  inc.report = s.dem_advance(k, inc.interface);
  const std::vector<double> y = returned_pressure(inc.report);
  results::CouplingRecord& r = inc.coupling.emplace();
  r.iterations = 1;
  r.pressure = pressure_;
  // Not iterated: the residual is the splitting error, what the next increment corrects.
  const PressureResidual res = pressure_residual(pressure_, y);
  r.pressure_residual = res.relative();
  r.displacement_change = std::nan("");
  r.converged = true;
  r.history.push_back({r.pressure_residual, r.displacement_change, res.difference});
  pressure_ = returned_ = y;
  inc.returned = returned_;
  return inc;
}

}  // namespace mushy::orchestrator
