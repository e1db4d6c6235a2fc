#pragma once
// The run's two services as a coupling scheme uses them: each request timed, and what the run
// is doing kept (the increment and the stage), so a failure names both.
//
//   set_fem(), set_dem()      once each, when started (a run may have either or both)
//   fem_setup, fem_advance, dem_advance, save, restore, restore_fem, save_dem_state   any order
//   the contract allows (proto/mushy/v1/mushy.proto)
//   stop()                    last: both services shut down
//
// fem_advance touches only the FEM's client and no member the others change, so it may run on
// another thread while the DEM works (pipelined one-way); the caller orders the calls.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/progress_line.h"
#include "orchestrator/service_handle.h"
#include "orchestrator/setup/case_setup.h"

namespace mushy::orchestrator {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class StrokeServices {
 public:
  StrokeServices(const RunSettings& settings, ProgressLine& progress);

  void set_fem(std::unique_ptr<ServiceHandle> fem) { fem_ = std::move(fem); }
  void set_dem(std::unique_ptr<ServiceHandle> dem) { dem_ = std::move(dem); }
  ServiceHandle* fem() const { return fem_.get(); }  // null: no FEM in the run
  ServiceHandle* dem() const { return dem_.get(); }  // null: no DEM in the run
  const RunSettings& settings() const { return settings_; }

  v1::SetupReply fem_setup(const v1::FemSetup& setup);
  // pressure: two-way, what the FEM takes (one value or one per segment, coupling.pressure).
  v1::InterfaceState fem_advance(std::uint32_t k, const std::vector<double>* pressure = nullptr);
  v1::DemReport dem_advance(std::uint32_t k, const v1::InterfaceState& target);
  // SaveState / RestoreState under `tag` in memory: both services, or the FEM alone.
  void save(const std::string& tag);
  void restore(const std::string& tag);
  void restore_fem(const std::string& tag);
  // The DEM's state written to `file` (a checkpoint), a name in its state folder (the run's).
  void save_dem_state(const std::string& tag, const std::string& file);
  void stop();

  // What the run is doing, for the message of a failure.
  void set_increment(std::uint32_t k) { increment_ = k; }
  void stage(std::string what) { stage_ = std::move(what); }
  std::uint32_t increment() const { return increment_; }
  std::string where() const;  // "increment 3 (dem_advance)", or the stage before the stroke
  void note(const std::string& line) { progress_.message(line); }
  void status(const std::string& line) { progress_.status(line); }

  double dem_time() const { return dem_time_; }    // s, in dem_advance so far
  double transport() const { return transport_; }  // s, of it not in the DEM's own work
  bool wants_frame(std::uint32_t k) const;

 private:
  const RunSettings& settings_;
  ProgressLine& progress_;
  std::unique_ptr<ServiceHandle> fem_, dem_;
  std::string stage_ = "starting the services";
  std::uint32_t increment_ = 0;
  double dem_time_ = 0.0, transport_ = 0.0;
};

}  // namespace mushy::orchestrator
