#pragma once
// A run over the stroke, increment by increment, in one of two modes:
//   one-way (the thesis's method): each FEM increment's interface drives the DEM;
//   none: no capsule and no FEM; the orchestrator moves two flat dies and the DEM follows;
//   fem-only: the capsule FEM alone (no grains, no DEM service).
//
//   run():  start_services → set_up → for each increment { interface → dem advance → record }
//           → finish (status, XDMF, plots, summary)
//
// Everything is flushed to results.h5 after each increment, so a failure (a service dies, a
// numerical error) ends the run with a message naming the service and the increment, and with
// every finished increment on disk and plotted.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "orchestrator/progress_line.h"
#include "orchestrator/results/interface_history.h"
#include "orchestrator/results/results.h"
#include "orchestrator/service_handle.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::orchestrator {

class StrokeRun {
 public:
  StrokeRun(const Case& c, RunSettings settings);
  // 0 on success; 1 when the run failed (the message has been printed and stored).
  int run();
  const std::filesystem::path& directory() const { return dir_; }

 private:
  void start_services();
  void set_up();
  void stroke();
  void finish(const std::string& status);
  v1::Envelope fem_advance(std::uint32_t k);
  bool wants_frame(std::uint32_t increment) const;
  // mode none: the flat dies at increment k (the billet's outline at k = 0).
  v1::InterfaceState rigid_dies(std::uint32_t k) const;
  bool with_fem() const {
    return settings_.mode == CouplingMode::kOneWay || settings_.mode == CouplingMode::kFemOnly;
  }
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
  std::string stage_ = "starting the services";
  std::uint32_t increment_ = 0;
  bool set_up_ = false;
  double transport_ = 0.0, dem_wall_ = 0.0, total_wall_ = 0.0;
};

}  // namespace mushy::orchestrator
