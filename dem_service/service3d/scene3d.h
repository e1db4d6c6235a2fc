#pragma once
// A 3D scene behind the DEM service (DemSetup.dimension = axisymmetric): the grains, their walls
// and what a report says about them. Two scenes: a capsule of spheroids or spheres inside the
// FEM's revolved interface (capsule_scene3d.h), and the mushy billet of spheres between flat
// dies with liquid cells (billet_scene3d.h). DemService keeps the contract's bookkeeping
// (increment order, the interface, tags); a scene does the physics.
#include <functional>
#include <memory>
#include <string>

#include "dem_service/engine/core/state_file.h"
#include "mushy/v1/mushy.pb.h"

namespace mushy::dem {

using Progress3DFn = std::function<void(const std::string& activity, double fraction)>;

class Scene3D {
 public:
  virtual ~Scene3D() = default;
  // Packs the grains in setup.initial_interface; the reply's packing and frame.
  virtual v1::SetupReply pack(const v1::DemSetup& setup, const Progress3DFn& progress) = 0;
  // The walls move from where they are to `to` over duration (s); the increment's report
  // (without the frame). Throws NumericalError (engine3d.h) or std::invalid_argument.
  virtual v1::DemReport advance(const v1::InterfaceState& to, double duration,
                                const Progress3DFn& progress) = 0;
  virtual v1::Frame frame() const = 0;
  // In-memory checkpoints under a tag (implicit coupling); restore throws ServiceError
  // UNKNOWN_STATE for a tag never saved.
  virtual void save(const std::string& tag) = 0;
  virtual void restore(const std::string& tag) = 0;
  // The whole state as sections of a state file (the engine's and the scene's own), and back:
  // a scene read from the file continues bit-identically. read_state leaves the scene as it was
  // when it throws (std::invalid_argument naming the file and the problem).
  virtual void write_state(dem::StateWriter& w) const = 0;
  virtual void read_state(const dem::StateFile& file) = 0;
};

// The scene a setup asks for; throws std::invalid_argument naming what is not allowed.
std::unique_ptr<Scene3D> make_scene_3d(const v1::DemSetup& setup);

}  // namespace mushy::dem
