#pragma once
// From a validated Case to what the run needs: the services' setup messages (the contract's
// FemSetup / DemSetup, SI throughout) and the orchestrator's own settings.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "support/case.h"

namespace mushy::orchestrator {

// one-way: FEM increments drive the DEM; two-way: the DEM's pressure drives the FEM back, once
// per increment (explicit) or iterated to a fixed point (implicit); none: no FEM, the
// orchestrator moves flat dies; kFemOnly: the capsule FEM alone, no grains; replay: the DEM
// follows a recorded interface history.
enum class CouplingMode { kOneWay, kTwoWayExplicit, kTwoWayImplicit, kNone, kFemOnly, kReplay };

// The coupling.* keys (two-way modes).
struct CouplingSettings {
  bool per_segment = false;  // coupling.pressure = segments
  std::string acceleration = "aitken";
  bool volume_held_predictor = true;  // coupling.predictor
  bool compliance_first_step = true;  // coupling.first_step
  double liquid_bulk_modulus = 0.0;   // Pa, liquid.cavity_bulk_modulus
  double relaxation = 0.5;
  std::uint32_t max_iterations = 30;
  double pressure_tolerance = 1e-2;      // of the pressure the FEM took
  double pressure_abs_tolerance = 1e5;   // Pa
  double pressure_scale = 1e6;           // Pa, the compliance probe's smallest step / 1e-3
  double displacement_tolerance = 1e-6;  // of the magnet height
  bool fail_on_no_convergence = true;
  int iqn_reuse = 0;
  std::optional<double> initial_pressure;  // Pa
};

// Where a service comes from: an executable to start, or an endpoint to connect to. Both unset:
// start the service executable that sits next to the orchestrator.
struct ServiceLocation {
  std::optional<std::string> executable;
  std::optional<std::string> endpoint;
  std::optional<std::string> keys;  // the client key file for `endpoint`
};

struct TransportSettings {
  std::chrono::milliseconds liveness{};         // silence after which a service is dead
  std::chrono::milliseconds heartbeat{};        // heartbeat interval asked of the services
  std::chrono::milliseconds startup_timeout{};  // a started service must answer Hello by then
  int retries = 0;                              // of a request whose reply timed out
  std::size_t max_message_size = 0;             // bytes
};

struct RunSettings {
  std::string name;
  std::uint64_t seed = 0;
  CouplingMode mode = CouplingMode::kOneWay;
  std::filesystem::path output_dir;
  std::vector<double> frames_at;  // reductions (fractions), ascending; empty key: every 2 %
  bool plots = true;
  bool progress = true;
  TransportSettings transport;
  ServiceLocation fem;
  ServiceLocation dem;
  double final_reduction = 0.0;  // fraction
  std::uint32_t increments = 0;
  std::filesystem::path replay_from;  // run.mode = replay: the recorded run's results.h5
  bool pipeline = true;               // one-way: the FEM runs one increment ahead of the DEM
  CouplingSettings coupling;
};

inline bool is_two_way(CouplingMode m) {
  return m == CouplingMode::kTwoWayExplicit || m == CouplingMode::kTwoWayImplicit;
}

// Every key declared with a wire target (support/case_schema.h) is copied onto its field of
// FemSetup or DemSetup by reflection; the few computed ones (run.mode -> scene,
// liquid.viscous_moment -> drag_moment_coefficient) by the hooks in make_dem_setup.
v1::FemSetup make_fem_setup(const Case& c);
// initial_interface is left empty: the orchestrator fills it from the FEM's SetupReply.
v1::DemSetup make_dem_setup(const Case& c);
RunSettings make_run_settings(const Case& c);

// The setups' fields no case key feeds: the orchestrator fills them during the run (the
// interface the FEM returns, a resumed run's state file). Every other field has a key (tested).
inline constexpr std::array<std::string_view, 2> kSetupFieldsWithoutKey = {
    "DemSetup.initial_interface", "DemSetup.state_file"};

// run.mode as the orchestrator's mode; std::logic_error for a value the schema allows but this
// mapping has not learnt.
CouplingMode to_coupling_mode(const std::string& value);

}  // namespace mushy::orchestrator
