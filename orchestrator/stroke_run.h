#pragma once
// A run over the stroke, increment by increment, in the mode the case names (run.mode), each
// mode a CouplingScheme (orchestrator/scheme/coupling_scheme.h):
//   one-way (the thesis's method): each FEM increment's interface drives the DEM (pipelined:
//     the FEM solves increment k+1 while the DEM follows k);
//   two-way-explicit: the FEM advances under the pressure the DEM last returned, the DEM follows;
//   two-way-implicit: each increment iterated (both services saved at its start and restored for
//     each new iterate) until the pressure and the interface settle, with a PressureUpdate;
//   replay: the DEM follows the interfaces recorded by an earlier run (no FEM);
//   none: no capsule and no FEM; the orchestrator moves two flat dies and the DEM follows;
//   fem-only: the capsule FEM alone (no grains, no DEM service).
//
//   run():  start_services → set_up → for each increment { the scheme's advance → record →
//           checkpoint } → finish (status, XDMF, plots, summary)
//
// Checkpoints: after each recorded increment the DEM writes its state to a file and a line goes
// to checkpoint.log; `mushy resume` continues from the last one (the FEM is re-advanced through
// the recorded increments, which reproduces them exactly, and checked against the record).
//
// Everything is flushed to results.h5 after each increment, so a failure (a service dies, a
// numerical error) ends the run with a message naming the service and the increment, and with
// every finished increment on disk and plotted.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "orchestrator/checkpoint_log.h"
#include "orchestrator/progress_line.h"
#include "orchestrator/quasi_static_watch.h"
#include "orchestrator/results/interface_history.h"
#include "orchestrator/results/results.h"
#include "orchestrator/scheme/coupling_scheme.h"
#include "orchestrator/scheme/stroke_services.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::orchestrator {

class StrokeRun {
 public:
  StrokeRun(const Case& c, RunSettings settings, std::optional<ResumeFrom> resume = {});
  StrokeRun(const StrokeRun&) = delete;  // the scheme and the services refer to the members
  StrokeRun& operator=(const StrokeRun&) = delete;
  // 0 on success; 1 when the run failed (the message has been printed and stored).
  int run();
  const std::filesystem::path& directory() const { return dir_; }

 private:
  void start_services();
  // Checkpoints need a DEM that writes its state to a file; the liquid cells are not in it yet.
  void decide_checkpoints();
  void set_up();
  // mushy resume: the DEM from its checkpoint, the FEM and the scheme brought to it.
  void resume(const v1::InterfaceState& fem_interface);
  std::string state_file_name(const std::filesystem::path& file) const;
  // DemSetup from the case, with the interface the grains are packed in.
  v1::Envelope dem_setup_request(const v1::InterfaceState& fem_interface) const;
  void pack_grains(const v1::SetupReply& fem_setup);
  void stroke();
  void finish(const std::string& status);
  void checkpoint(std::uint32_t k, const Increment* increment);

  const Case& case_;
  RunSettings settings_;
  std::filesystem::path dir_;
  ProgressLine progress_;
  StrokeServices services_;
  std::unique_ptr<CouplingScheme> scheme_;
  std::unique_ptr<results::ResultsWriter> writer_;
  std::optional<ResumeFrom> resume_;
  std::vector<v1::InterfaceState> recorded_;  // resume: the interfaces 1..k the run had recorded
  CheckpointLog log_;
  QuasiStaticWatch watch_;  // time.max_inertial_number over the increments of this run
  bool checkpoints_ = false;
  bool set_up_ = false;
  double dem_wall_ = 0.0, total_wall_ = 0.0;
};

}  // namespace mushy::orchestrator
