#pragma once
// run.mode = none: no capsule and no FEM; the orchestrator moves two flat dies (the billet's
// upper and lower faces) and the DEM follows.
#include "orchestrator/scheme/coupling_scheme.h"

namespace mushy::orchestrator {

class RigidDiesScheme : public CouplingScheme {
 public:
  RigidDiesScheme(const Case& c, const RunSettings& settings) : case_(c), settings_(settings) {}
  bool uses_fem() const override { return false; }
  void start(StrokeServices& s) override;
  std::string fem_backend(const StrokeServices& /*s*/) const override { return "none"; }
  v1::SetupReply set_up(StrokeServices& s) override;
  v1::InterfaceState packing_interface(const v1::InterfaceState& setup) const override;
  Increment advance(StrokeServices& s, std::uint32_t k) override;

 private:
  // The flat dies at increment k (with the billet's outline at k = 0).
  v1::InterfaceState dies(std::uint32_t k) const;

  const Case& case_;
  const RunSettings& settings_;
};

}  // namespace mushy::orchestrator
