#pragma once
// Grains (prolate spheroids [4.1] or spheres) in the revolved interface of an axisymmetric FEM
// run (thesis chapter 4): packed in the initial cylinder, then every increment the meridian
// profile moves linearly to the FEM's next one. The revolved wall is the frustum of each FEM
// segment (revolved_profile.h: exact for the polyline, chord error h²κ/8 against a curved
// interface); the capsule's top and bottom are frustums (annuli) too, no separate dies.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem_service/engine3d/engine3d.h"
#include "dem_service/scenes/cavity_liquid.h"
#include "dem_service/scenes/scene.h"
#include "proto/wire/checkpoints.h"

namespace mushy::dem {

template <class Kernel>
class CapsuleScene3D final : public Scene {
 public:
  explicit CapsuleScene3D(const v1::DemSetup& setup);

  v1::SetupReply pack(const v1::DemSetup& setup, const ProgressFn& progress) override;
  v1::DemReport advance(const v1::InterfaceState& to, double duration,
                        const ProgressFn& progress) override;
  v1::Frame frame() const override;
  ParamList parameters() const override;
  unsigned threads() const override { return engine_.threads(); }
  void save(const std::string& tag) override;
  void restore(const std::string& tag) override;
  void write_state(dem::StateWriter& w) const override;
  void read_state(const dem::StateFile& file) override;

 private:
  v1::DemReport report(const dem3d::IncrementStats3D& s, const v1::InterfaceState& at) const;
  double liquid_volume() const;  // revolved cavity minus the grains (m³)

  dem3d::Engine3D<Kernel> engine_;
  std::uint32_t grid_nr_ = 4, grid_nz_ = 4;
  double time_scaling_ = 1.0;
  CavityLiquid liquid_;
  wire::Checkpoints<typename dem3d::Engine3D<Kernel>::State> saved_;
};

extern template class CapsuleScene3D<dem3d::SphereKernel>;
extern template class CapsuleScene3D<dem3d::SpheroidKernel>;

}  // namespace mushy::dem
