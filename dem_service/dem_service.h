#pragma once
// The DEM side of the contract: turns DemSetup / DemAdvance / SaveState / RestoreState
// requests into calls on the run's scene (scenes/scene.h; see proto/mushy/v1/mushy.proto for
// the call order). The service keeps only the contract's bookkeeping: the increment order, the
// interface the walls stand at, the tags of saved states and the state file's framing.
//
// State files ("state-file" capability): SaveState.path writes the scene's state and the
// service's own (section "dem_service": the interface) to one file; RestoreState.path and
// DemSetup.state_file read it back, and the run then continues bit-identically to the one that
// wrote it.
#include <memory>
#include <string>

#include "dem_service/scenes/scene.h"
#include "mushy/v1/mushy.pb.h"
#include "proto/wire/checkpoints.h"
#include "proto/wire/progress.h"
#include "proto/wire/state_folder.h"

namespace mushy::dem {

class DemService {
 public:
  // State files are read and written only inside `states` (the --state-dir folder).
  explicit DemService(wire::StateFolder states = {}) : states_(std::move(states)) {}

  // The server's handler: one request in, one reply out. Throws wire::ServiceError.
  v1::Envelope handle(const v1::Envelope& request, wire::Progress& progress);

 private:
  v1::Envelope setup(const v1::DemSetup& s, wire::Progress& progress);
  v1::Envelope advance(const v1::DemAdvance& a, wire::Progress& progress);
  v1::Envelope save_state(const v1::SaveState& s);
  v1::Envelope restore_state(const v1::RestoreState& s);
  // Throw std::invalid_argument naming the path and the problem; read leaves the service as it
  // was when it throws.
  void write_state_file(const std::string& path) const;
  void read_state_file(const std::string& path);
  void check_overlap(const v1::DemReport& r) const;  // throws NUMERICAL beyond time.max_overlap

  wire::StateFolder states_;
  std::unique_ptr<Scene> scene_;
  double max_overlap_ = 0.0;                     // time.max_overlap of the setup
  v1::InterfaceState interface_;                 // where the scene's walls are now
  wire::Checkpoints<v1::InterfaceState> saved_;  // the interface per saved tag
};

}  // namespace mushy::dem
