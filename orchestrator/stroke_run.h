#pragma once
// A run over the stroke, increment by increment, in the mode the case names:
//   one-way (the thesis's method): each FEM increment's interface drives the DEM (pipelined:
//     the FEM solves increment k+1 while the DEM follows k);
//   two-way-explicit: the FEM advances under the pressure the DEM last returned, the DEM follows;
//   two-way-implicit: each increment iterated (both services saved at its start and restored for
//     each new iterate) until the pressure and the interface settle, with a PressureUpdate;
//   replay: the DEM follows the interfaces recorded by an earlier run (no FEM);
//   none: no capsule and no FEM; the orchestrator moves two flat dies and the DEM follows;
//   fem-only: the capsule FEM alone (no grains, no DEM service).
//
//   run():  start_services → set_up → for each increment { interface → dem advance → record →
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
#include "orchestrator/coupling/pressure_update.h"
#include "orchestrator/progress_line.h"
#include "orchestrator/results/interface_history.h"
#include "orchestrator/results/results.h"
#include "orchestrator/service_handle.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::orchestrator {

// Where a resumed run starts: its last checkpoint and what the FEM took before it.
struct ResumeFrom {
  CheckpointLog::Entry checkpoint;
  std::vector<std::vector<double>> pressures;  // increments 1..checkpoint (two-way), else empty
  bool iqn_memory_lost = false;                // coupling.iqn_reuse > 0: the memory restarts
};

class StrokeRun {
 public:
  StrokeRun(const Case& c, RunSettings settings, std::optional<ResumeFrom> resume = {});
  // 0 on success; 1 when the run failed (the message has been printed and stored).
  int run();
  const std::filesystem::path& directory() const { return dir_; }

 private:
  void start_services();
  void set_up();
  // DemSetup from the case, with the interface the grains are packed in.
  v1::Envelope dem_setup_request(const v1::InterfaceState& fem_interface) const;
  void stroke();
  void finish(const std::string& status);
  // pressure: two-way, what the FEM takes (one value or one per segment).
  v1::Envelope fem_advance(std::uint32_t k, const std::vector<double>* pressure = nullptr);
  v1::DemReport dem_advance(std::uint32_t k, const v1::InterfaceState& target);
  // The pressure the DEM returned, as coupling.pressure asks (mean or per segment).
  std::vector<double> returned_pressure(const v1::DemReport& r) const;
  // One two-way increment: the accepted interface and report, and its coupling record.
  results::CouplingRecord explicit_increment(std::uint32_t k, v1::InterfaceState& iface,
                                             v1::DemReport& report, double& fem_time);
  results::CouplingRecord implicit_increment(std::uint32_t k, v1::InterfaceState& iface,
                                             v1::DemReport& report, double& fem_time);
  void save_services(const std::string& tag);
  void restore_services(const std::string& tag);
  void restore_fem(const std::string& tag);
  void checkpoint(std::uint32_t k, const results::CouplingRecord* record);
  // mushy resume: the FEM re-advanced through the recorded increments, checked against them.
  void fast_forward_fem();
  bool wants_frame(std::uint32_t increment) const;
  // mode none: the flat dies at increment k (the billet's outline at k = 0).
  v1::InterfaceState rigid_dies(std::uint32_t k) const;
  bool with_fem() const {
    return settings_.mode == CouplingMode::kOneWay || settings_.mode == CouplingMode::kFemOnly ||
           two_way();
  }
  bool two_way() const { return is_two_way(settings_.mode); }
  bool replay() const { return settings_.mode == CouplingMode::kReplay; }
  bool with_dem() const { return settings_.mode != CouplingMode::kFemOnly; }
  // mode fem-only: what stands for the DEM's report (every measured value NaN: "not computed").
  static v1::DemReport no_dem_report(const v1::InterfaceState& iface);

  const Case& case_;
  RunSettings settings_;
  std::filesystem::path dir_;
  ProgressLine progress_;
  std::unique_ptr<ServiceHandle> fem_, dem_;
  std::unique_ptr<results::ResultsWriter> writer_;
  std::unique_ptr<results::InterfaceHistory> history_;  // run.mode = replay
  std::optional<ResumeFrom> resume_;
  std::vector<v1::InterfaceState> recorded_;  // resume: the interfaces 1..k the run had recorded
  double resume_worst_ = 0.0;                 // resume: largest difference from the record (m)
  CheckpointLog log_;
  bool checkpoints_ = false;
  std::unique_ptr<PressureUpdate> update_;
  std::vector<double> pressure_;  // two-way: what the FEM takes next (or the implicit predictor)
  std::vector<double> returned_;  // two-way: the DEM's last answer
  std::size_t segments_ = 0;      // interface segments
  double magnet_height_ = 0.0;
  std::uint32_t unconverged_ = 0, iterations_ = 0;
  std::string stage_ = "starting the services";
  std::uint32_t increment_ = 0;
  bool set_up_ = false;
  double transport_ = 0.0, dem_wall_ = 0.0, total_wall_ = 0.0, dem_time_ = 0.0;
};

}  // namespace mushy::orchestrator
