#pragma once
// The light analytic FEM backend: the magnet cavity (width w0, height h0) upset between flat
// dies at constant volume in plane strain, or a cylinder (diameter w0) in axisymmetry,
// optionally barrelled. It reports the interface the
// way a real FEM would: node positions per increment, moving with the material.
//
// At reduction r the height is h = h0 (1 − r), q = h0/h; a reference point (X, Y) maps to
//   y = Y / q,   x = X λ (1 + c (1 − s²)),   s = 2Y/h0 − 1,
// with the bulge c = β (q − 1) (β = fem.barrelling) and λ = q / (1 + 2c/3), which keeps the
// cavity's area w0 h0 exactly (∫ width dy = w0 λ h (1 + 2c/3)). β = 0 is homogeneous upsetting.
// Axisymmetric: x is the radius and the interface the meridian profile (InterfaceState.meridian,
// from the axis at the bottom to the axis at the top, as the deal.II backend reports it),
// λ = √(q / (1 + 4c/3 + 8c²/15)) keeps π ∫ r² dz, and magnet_volume is the profile revolved.
// Without a prescribed pressure the magnet pressure is fem.hold_pressure and the die load is
// unset. For two-way coupling the backend is a viscous capsule: under a cavity pressure p the
// volume ratio J = V/V0 grows by Δt (p − p_hold)/μ per increment (μ = fem.capsule_viscosity),
// and x is stretched by J on top of the volume-keeping motion above. A pressure per segment acts
// through its length-weighted mean (this backend has one degree of freedom, the volume).
#include "fem_service/fem_backend.h"
#include "support/vec2.h"

namespace mushy::fem {

class KinematicBackend final : public FemBackend {
 public:
  std::string name() const override { return "kinematic"; }
  std::vector<std::string> capabilities() const override {
    return {"plane-strain", "axisymmetric", "save-restore", "barrelling", "prescribed-pressure"};
  }
  v1::InterfaceState setup(const v1::FemSetup& setup) override;
  // Read from the setup this backend keeps and moves the cavity by (setup_).
  ParamList parameters() const override;
  v1::InterfaceState advance(const v1::FemAdvance& request, wire::Progress& progress) override;
  std::unique_ptr<State> save() const override;
  void restore(const State& state) override;

  // The interface at reduction r (exposed for tests).
  // J is the cavity's volume over its initial volume.
  v1::InterfaceState state_at(std::uint32_t increment, double reduction, double J = 1.0) const;

 private:
  struct Saved;
  v1::FemSetup setup_;
  std::vector<Vec2> reference_;  // undeformed cavity, counter-clockwise (axisymmetric: the half)
  std::uint32_t increment_ = 0;
  double volume_ratio_ = 1.0;  // J after increment_
};

}  // namespace mushy::fem
