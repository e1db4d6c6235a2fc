#include "orchestrator/coupling/iqn_ils.h"

#include <cmath>

namespace mushy::orchestrator {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

void IqnIls::begin_increment() {
  if (reuse_ > 0 && !current_.empty()) {
    kept_.push_front(std::move(current_));
    while (static_cast<int>(kept_.size()) > reuse_) kept_.pop_back();
  }
  current_.clear();
  first_ = omega0_;
  last_r_.clear();
  last_y_.clear();
}

std::vector<double> IqnIls::next(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = y[i] - x[i];
  if (!last_r_.empty()) {
    Column c{std::vector<double>(n), std::vector<double>(n)};
    for (std::size_t i = 0; i < n; ++i) {
      c.v[i] = r[i] - last_r_[i];
      c.w[i] = y[i] - last_y_[i];
    }
    current_.push_back(std::move(c));
  }
  last_r_ = r;
  last_y_ = y;

  // Newest first: this increment's columns, then the kept increments'.
  std::vector<const Column*> cols;
  for (auto it = current_.rbegin(); it != current_.rend(); ++it) cols.push_back(&*it);
  for (const auto& inc : kept_)
    for (auto it = inc.rbegin(); it != inc.rend(); ++it) cols.push_back(&*it);

  // Modified Gram-Schmidt QR of V, dropping a column whose part orthogonal to the newer ones
  // is below filter × its norm (it would make the least squares ill-posed).
  std::vector<std::vector<double>> q;
  std::vector<std::vector<double>> rcoef;  // R's columns (upper part), one per kept column
  std::vector<const Column*> used;
  for (const Column* c : cols) {
    if (q.size() >= n) break;  // V cannot have more independent columns than rows
    std::vector<double> v = c->v;
    const double norm0 = std::sqrt(dot(v, v));
    if (!(norm0 > 0.0)) continue;
    std::vector<double> coef(q.size() + 1, 0.0);
    for (std::size_t j = 0; j < q.size(); ++j) {
      coef[j] = dot(q[j], v);
      for (std::size_t i = 0; i < n; ++i) v[i] -= coef[j] * q[j][i];
    }
    const double norm = std::sqrt(dot(v, v));
    if (!(norm > filter_ * norm0)) continue;
    for (double& e : v) e /= norm;
    coef.back() = norm;
    q.push_back(std::move(v));
    rcoef.push_back(std::move(coef));
    used.push_back(c);
  }
  columns_ = static_cast<int>(used.size());
  if (used.empty()) {
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = x[i] + first_ * r[i];
    return out;
  }
  // R c = −Qᵀ r by back substitution.
  const std::size_t m = used.size();
  std::vector<double> c(m);
  for (std::size_t k = m; k-- > 0;) {
    double s = -dot(q[k], r);
    for (std::size_t j = k + 1; j < m; ++j) s -= rcoef[j][k] * c[j];
    c[k] = s / rcoef[k][k];
  }
  std::vector<double> out = y;
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t i = 0; i < n; ++i) out[i] += used[j]->w[i] * c[j];
  return out;
}

}  // namespace mushy::orchestrator
