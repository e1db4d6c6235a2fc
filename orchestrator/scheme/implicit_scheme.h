#pragma once
// run.mode = two-way-implicit: each increment iterated until the pressure and the interface
// settle. Both services are saved at the increment's start and restored for each new iterate;
// the PressureUpdate (coupling.acceleration: constant, Aitken, IQN-ILS) gives the next pressure.
//
// Per increment: save → [predictor: the FEM's volume-holding pressure, FEM restored] →
// [probe: the FEM's compliance, FEM restored] → iterates { [restore both] → FEM → DEM →
// residuals → converged or next pressure } → accepted (or, not converged, failed or noted).
#include <memory>

#include "orchestrator/coupling/pressure_update.h"
#include "orchestrator/scheme/two_way_scheme.h"

namespace mushy::orchestrator {

class ImplicitScheme : public TwoWayScheme {
 public:
  ImplicitScheme(const Case& c, const RunSettings& settings);
  Increment advance(StrokeServices& s, std::uint32_t k) override;
  // Iterates over the increments run, and how many did not converge.
  std::string summary(std::uint32_t increments) const override;

 private:
  // The first iterate's pressure, and the FEM's volume at a probe dp below it (dp = 0: none).
  struct Start {
    std::vector<double> x;
    double probe_dp = 0.0, probe_volume = 0.0;
  };
  Start start_increment(StrokeServices& s, std::uint32_t k, double& fem_time);
  // The first update's step from the probed compliance (the Newton step of the liquid's map).
  void first_step(const Start& st, const v1::InterfaceState& iface, const v1::DemReport& report);
  // Not converged: a failure (coupling.on_no_convergence = fail) or a note.
  void not_converged(StrokeServices& s, std::uint32_t k, const results::CouplingRecord& r);

  std::unique_ptr<PressureUpdate> update_;
  std::uint32_t unconverged_ = 0, iterations_ = 0;
};

}  // namespace mushy::orchestrator
