#pragma once
// The plane-strain scenes on the 2D engine (engine2d/engine.h): ellipses or discs in the FEM's
// cavity polygon (capsule, thesis chapters 2 and 3) or a billet of discs between flat dies
// with liquid cells (chapter 5). One scene class: the engine holds either wall.
//
// With liquid.cavity_bulk_modulus (two-way coupling) the cavity's liquid answers its volume
// change with p = K (1 − V/V0), V the cavity's area less the grains', times the thickness.
#include <map>
#include <string>

#include "dem_service/engine2d/engine.h"
#include "dem_service/scenes/cavity_liquid.h"
#include "dem_service/scenes/scene.h"

namespace mushy::dem {

class PlaneScene final : public Scene {
 public:
  // Throws std::invalid_argument naming the setup field that is not allowed.
  explicit PlaneScene(const v1::DemSetup& setup);

  v1::SetupReply pack(const v1::DemSetup& setup, const ProgressFn& progress) override;
  v1::DemReport advance(const v1::InterfaceState& to, double duration,
                        const ProgressFn& progress) override;
  v1::Frame frame() const override;
  ParamList parameters() const override;
  unsigned threads() const override { return engine_.threads(); }
  void save(const std::string& tag) override;
  void restore(const std::string& tag) override;
  void write_state(StateWriter& w) const override;
  void read_state(const StateFile& file) override;

  // The 2D engine's parameters from a setup; throws std::invalid_argument.
  static EngineParams params_from(const v1::DemSetup& setup);

 private:
  v1::DemReport report(const IncrementStats& s, const v1::InterfaceState& at) const;

  Engine engine_;
  CavityLiquid liquid_;  // capsule only
  std::map<std::string, Engine::State> saved_;
};

}  // namespace mushy::dem
