#pragma once
// How a run couples the FEM and the DEM over the stroke (run.mode): which services it needs,
// where each increment's interface comes from and what the FEM takes back. StrokeRun is one
// loop over the increments that asks its scheme for each; the services are StrokeServices'.
//
//   uses_fem(), uses_dem()         any time: which services the run starts
//   start(s)                       once, after the FEM is started (if used), before the DEM:
//                                  what the scheme reads or says before the set-up
//   fem_backend(s)                 after start: what results.h5 names as the interface's source
//   set_up(s) -> SetupReply        once: the FEM's set-up, or what stands for it (the interface
//                                  at 0 %)
//   packing_interface(iface)       before the DEM's set-up: the outline the grains are packed in
//   [resume(s, from, recorded)]    a resumed run only, once, after set_up and the DEM's restart:
//                                  the FEM and the scheme brought to the checkpoint
//   advance(s, k) -> Increment     k = first..n in order: one increment, accepted
//   summary(increments)            after the last increment: a closing line, or ""
//   stop()                         last, also after a failure: nothing of the scheme still runs
//
// Implementations, one per run.mode: OneWayScheme, ExplicitScheme, ImplicitScheme (with a
// PressureUpdate), ReplayScheme, RigidDiesScheme (none), FemOnlyScheme. What those with an FEM
// share is FemScheme's, what the two-way ones share TwoWayScheme's.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/checkpoint_log.h"
#include "orchestrator/results/coupling_record.h"
#include "orchestrator/scheme/stroke_services.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::orchestrator {

// Where a resumed run starts: its last checkpoint and what the FEM took before it.
struct ResumeFrom {
  CheckpointLog::Entry checkpoint;
  std::vector<std::vector<double>> pressures;  // increments 1..checkpoint (two-way), else empty
  bool iqn_memory_lost = false;                // coupling.iqn_reuse > 0: the memory restarts
};

// One accepted increment, as results.h5 records it.
struct Increment {
  v1::InterfaceState interface;
  v1::DemReport report;  // fem-only: every measured value NaN ("not computed")
  std::optional<results::CouplingRecord> coupling;  // two-way
  std::vector<double> returned;                     // two-way: the DEM's last answer
  double fem_time = 0.0;                            // s
};

class CouplingScheme {
 public:
  virtual ~CouplingScheme() = default;
  virtual bool uses_fem() const = 0;
  virtual bool uses_dem() const { return true; }
  virtual void start(StrokeServices& /*s*/) {}
  virtual std::string fem_backend(const StrokeServices& s) const = 0;
  virtual v1::SetupReply set_up(StrokeServices& s) = 0;
  virtual v1::InterfaceState packing_interface(const v1::InterfaceState& setup) const {
    return setup;
  }
  // recorded: the interfaces 1..checkpoint the run wrote (read when the run has an FEM).
  // Returns what to add to the "resumed after increment k" line.
  virtual std::string resume(StrokeServices& /*s*/, const ResumeFrom& /*from*/,
                             const std::vector<v1::InterfaceState>& /*recorded*/) {
    return "";
  }
  virtual Increment advance(StrokeServices& s, std::uint32_t k) = 0;
  virtual std::string summary(std::uint32_t /*increments*/) const { return ""; }
  virtual void stop() {}
};

// run.mode onto its scheme.
std::unique_ptr<CouplingScheme> make_coupling_scheme(const Case& c, const RunSettings& settings);

}  // namespace mushy::orchestrator
