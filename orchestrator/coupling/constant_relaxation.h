#pragma once
// x ← x + ω (H(x) − x): converges when |1 − ω (1 − H')| < 1, i.e. for a stiff liquid only with
// a small ω. The baseline the accelerated updates are measured against.
#include "orchestrator/coupling/pressure_update.h"

namespace mushy::orchestrator {

class ConstantRelaxation final : public PressureUpdate {
 public:
  explicit ConstantRelaxation(double omega) : omega_(omega) {}
  void begin_increment() override {}
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& y) override;
  std::string name() const override { return "constant"; }

 private:
  double omega_;
};

}  // namespace mushy::orchestrator
