#pragma once
// The DEM side of the contract: turns DemSetup / DemAdvance / SaveState / RestoreState
// requests into calls on the engine (see proto/mushy/v1/mushy.proto for the call order).
//
// State files ("state-file" capability): SaveState.path writes the engine's checkpoint and the
// service's own between-increment state (section "dem_service": the interface, the cavity
// liquid's K and V0) to one file; RestoreState.path and DemSetup.state_file read it back, and
// the run then continues bit-identically to the one that wrote it.
//
// DemSetup.dimension = axisymmetric runs a 3D scene (service3d/scene3d.h) instead of the 2D
// engine: spheroids or spheres in the revolved interface, or a billet of spheres with liquid
// tetrahedra. The capsule scene's state file holds the 3D engine's state and the scene's own
// (the billet's liquid cells are not in one yet).
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "dem_service/engine/core/engine.h"
#include "dem_service/service3d/scene3d.h"
#include "mushy/v1/mushy.pb.h"
#include "proto/wire/checkpoints.h"
#include "proto/wire/progress.h"

namespace mushy::dem {

class DemService {
 public:
  // The server's handler: one request in, one reply out. Throws wire::ServiceError.
  v1::Envelope handle(const v1::Envelope& request, wire::Progress& progress);

  static EngineParams params_from(const v1::DemSetup& setup);
  static v1::Frame frame_of(const Particles& p, const liquid::LiquidCells2D* cells = nullptr);

 private:
  v1::Envelope setup(const v1::DemSetup& s, wire::Progress& progress);
  v1::Envelope resume(const v1::DemSetup& s);
  v1::Envelope advance(const v1::DemAdvance& a, wire::Progress& progress);
  v1::DemReport report(const IncrementStats& stats) const;
  // Throw std::invalid_argument naming the path and the problem; read leaves the service as it
  // was when it throws. Both need the engine or the 3D scene.
  void write_state_file(const std::string& path) const;
  void read_state_file(const std::string& path);

  struct Saved {
    Engine::State state;
    v1::InterfaceState interface;
  };
  v1::Envelope setup_3d(const v1::DemSetup& s, wire::Progress& progress);

  std::unique_ptr<Engine> engine_;
  std::unique_ptr<Scene3D> scene3d_;               // axisymmetric runs, instead of engine_
  wire::Checkpoints<v1::InterfaceState> saved3d_;  // their interfaces per tag
  v1::InterfaceState interface_;                   // where the engine's wall is now
  // The cavity liquid's bulk response (LiquidParams.cavity_bulk_modulus): K and the liquid
  // volume after packing. Constant over the run: not part of an in-memory checkpoint, but in
  // the state file (a resumed service does not pack).
  std::optional<double> cavity_bulk_modulus_;
  double liquid_volume0_ = 0.0;
  wire::Checkpoints<Saved> saved_;
};

}  // namespace mushy::dem
