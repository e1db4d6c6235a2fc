#pragma once
// run.mode = replay: no FEM; the DEM follows the interfaces an earlier run recorded
// (run.replay_from), increment by increment.
#include "orchestrator/results/interface_history.h"
#include "orchestrator/scheme/coupling_scheme.h"

namespace mushy::orchestrator {

class ReplayScheme : public CouplingScheme {
 public:
  explicit ReplayScheme(const RunSettings& settings) : settings_(settings) {}
  bool uses_fem() const override { return false; }
  void start(StrokeServices& s) override;
  std::string fem_backend(const StrokeServices& /*s*/) const override { return "replay"; }
  v1::SetupReply set_up(StrokeServices& s) override;
  Increment advance(StrokeServices& s, std::uint32_t k) override;

 private:
  const RunSettings& settings_;
  std::unique_ptr<results::InterfaceHistory> history_;
};

}  // namespace mushy::orchestrator
