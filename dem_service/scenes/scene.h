#pragma once
// A DEM scene behind the service: the grains, their walls and what a report says about them.
// Every kind of run is one: the plane-strain capsule or billet on the 2D engine
// (plane_scene.h), the axisymmetric capsule of spheroids or spheres (capsule_scene3d.h) and the
// billet of spheres with liquid tetrahedra (billet_scene3d.h). DemService keeps the contract's
// bookkeeping (increment order, the interface, tags, the state file's framing); a scene does
// the physics.
//
// Call order: pack (or read_state, for a resumed run) once, then advance per increment, with
// save / restore around an increment that implicit coupling redoes.
#include <memory>
#include <string>

#include "dem_service/common/numerical_error.h"
#include "dem_service/state/state_file.h"
#include "mushy/v1/mushy.pb.h"
#include "support/param_text.h"

namespace mushy::dem {

class Scene {
 public:
  virtual ~Scene() = default;
  // Packs the grains in setup.initial_interface; the reply's packing and frame (the service
  // adds the interface). Throws std::invalid_argument or NumericalError.
  virtual v1::SetupReply pack(const v1::DemSetup& setup, const ProgressFn& progress) = 0;
  // The walls move from where they are to `to` over duration (s); the increment's report
  // (without the frame). Throws NumericalError or std::invalid_argument.
  virtual v1::DemReport advance(const v1::InterfaceState& to, double duration,
                                const ProgressFn& progress) = 0;
  virtual v1::Frame frame() const = 0;
  // The case keys this scene took, read back from the parameters it built, in canonical text
  // (scene_parameters.h); the service echoes them in SetupReply.parameters.
  virtual ParamList parameters() const = 0;
  // The threads the engine's step loops run on (run.threads resolved).
  virtual unsigned threads() const { return 1; }
  // In-memory checkpoints under a tag (implicit coupling). The service checks that a tag was
  // saved before it asks for a restore.
  virtual void save(const std::string& tag) = 0;
  virtual void restore(const std::string& tag) = 0;
  // The whole state as sections of a state file, and back: a scene read from the file
  // continues bit-identically. read_state leaves the scene as it was when it throws
  // (std::invalid_argument naming the file and the problem).
  virtual void write_state(StateWriter& w) const = 0;
  virtual void read_state(const StateFile& file) = 0;
};

// The scene a setup asks for; throws std::invalid_argument naming what is not allowed.
std::unique_ptr<Scene> make_scene(const v1::DemSetup& setup);

}  // namespace mushy::dem
