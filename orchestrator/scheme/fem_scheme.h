#pragma once
// What the schemes with a capsule FEM share (one-way, fem-only, two-way): the FEM's set-up, and
// on resume the FEM re-advanced through the recorded increments, checked against the record.
#include "orchestrator/scheme/coupling_scheme.h"

namespace mushy::orchestrator {

class FemScheme : public CouplingScheme {
 public:
  FemScheme(const Case& c, const RunSettings& settings);
  bool uses_fem() const override { return true; }
  std::string fem_backend(const StrokeServices& s) const override;
  v1::SetupReply set_up(StrokeServices& s) override;
  std::string resume(StrokeServices& s, const ResumeFrom& from,
                     const std::vector<v1::InterfaceState>& recorded) override;

 protected:
  // What the FEM took at increment k (1-based) before the checkpoint; null: no pressure.
  virtual const std::vector<double>* taken(const ResumeFrom& /*from*/, std::uint32_t /*k*/) const {
    return nullptr;
  }

  const Case& case_;
  const RunSettings& settings_;
  double magnet_height_;
};

}  // namespace mushy::orchestrator
