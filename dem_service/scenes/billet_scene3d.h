#pragma once
// The mushy billet of spheres upset between flat dies, no FEM (thesis chapter 6): Billet3D's
// packing, settling and liquid cells, with the dies moved to each increment's positions over
// the increment's duration (the orchestrator's clock, like the 2D billet).
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "dem_service/scenes/billet3d.h"
#include "dem_service/scenes/scene.h"
#include "proto/wire/checkpoints.h"

namespace mushy::dem {

class BilletScene3D final : public Scene {
 public:
  explicit BilletScene3D(const v1::DemSetup& setup);

  v1::SetupReply pack(const v1::DemSetup& setup, const ProgressFn& progress) override;
  v1::DemReport advance(const v1::InterfaceState& to, double duration,
                        const ProgressFn& progress) override;
  v1::Frame frame() const override;
  ParamList parameters() const override;
  unsigned threads() const override { return billet_ ? billet_->engine().threads() : 1; }
  // The whole state, the liquid cells included (Billet3D::write_state): in memory by tag, and
  // as a state file (sections "engine3d" and "billet3d"). Either continues bit-identically.
  void save(const std::string& tag) override;
  void restore(const std::string& tag) override;
  void write_state(dem::StateWriter& w) const override;
  void read_state(const dem::StateFile& file) override;

 private:
  v1::DemReport report(const dem3d::IncrementStats3D& s, const v1::InterfaceState& at,
                       std::uint64_t rebuilds, double triangulation_s, double pressure_s) const;

  dem3d::Billet3DParams params_;
  std::unique_ptr<dem3d::Billet3D> billet_;
  std::map<std::string, std::string> saved_;  // save(tag): the state file's bytes
  std::uint32_t grid_nr_ = 4, grid_nz_ = 4;
  double time_scaling_ = 1.0;
  double volume0_ = 0.0;  // πR²H of the packing cylinder
};

// The billet's parameters from a setup (liquid.model cells / cells-volume, spheres).
dem3d::Billet3DParams billet3d_params_from(const v1::DemSetup& setup);

}  // namespace mushy::dem
