#pragma once
// Aitken's dynamic relaxation in the vector form of Irons and Tuck (Küttler and Wall 2008):
//   ω_i = −ω_{i−1} r_{i−1}·(r_i − r_{i−1}) / |r_i − r_{i−1}|²,   x ← x + ω_i r_i,
// with r = H(x) − x. For a single pressure it is the secant method. Each increment starts with
// the case's relaxation factor.
#include "orchestrator/coupling/pressure_update.h"

namespace mushy::orchestrator {

class AitkenRelaxation final : public PressureUpdate {
 public:
  explicit AitkenRelaxation(double initial_omega) : omega0_(initial_omega) {}
  void begin_increment() override {
    previous_.clear();
    first_ = omega0_;
  }
  void set_first_step(double omega) override { first_ = omega; }
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& y) override;
  std::string name() const override { return "aitken"; }
  double omega() const { return omega_; }

 private:
  double omega0_, omega_ = 0.0, first_ = omega0_;
  std::vector<double> previous_;  // r of the previous iterate (empty: first of the increment)
};

}  // namespace mushy::orchestrator
