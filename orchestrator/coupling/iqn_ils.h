#pragma once
// Interface quasi-Newton with an inverse Jacobian from least squares, IQN-ILS (Degroote, Bathe
// and Vierendeels 2009). From the iterates' residuals r = H(x) − x and outputs y = H(x):
//   V = [r_{k} − r_{k−1}, …],  W = [y_{k} − y_{k−1}, …],  c = argmin |V c + r_k|,
//   x_{k+1} = y_k + W c.
// The first iterate of an increment without kept columns is under-relaxed. Columns that are
// nearly linearly dependent on newer ones are dropped (QR filter), so the least-squares problem
// stays well posed; with `reuse` > 0 the columns of that many earlier increments are kept.
// On an affine H of n pressures it converges in at most n + 1 iterates.
#include <deque>

#include "orchestrator/coupling/pressure_update.h"

namespace mushy::orchestrator {

class IqnIls final : public PressureUpdate {
 public:
  IqnIls(double initial_omega, int reuse, double filter = 1e-10)
      : omega0_(initial_omega), reuse_(reuse), filter_(filter) {}
  void begin_increment() override;
  void set_first_step(double omega) override { first_ = omega; }
  std::vector<double> next(const std::vector<double>& x, const std::vector<double>& y) override;
  std::string name() const override { return "iqn-ils"; }
  // Columns used by the last update (after filtering).
  int columns() const { return columns_; }

 private:
  struct Column {
    std::vector<double> v, w;
  };
  double omega0_, first_ = omega0_;
  int reuse_;
  double filter_;
  int columns_ = 0;
  std::vector<double> last_r_, last_y_;   // of the previous iterate in this increment
  std::vector<Column> current_;           // this increment's columns, newest last
  std::deque<std::vector<Column>> kept_;  // earlier increments', newest first
};

}  // namespace mushy::orchestrator
