#include "orchestrator/batch/response_surface.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace mushy::batch {

std::size_t QuadraticSurface::terms(std::size_t d) {
  return 1 + d + d * (d + 1) / 2;
}

std::vector<double> QuadraticSurface::basis(const std::vector<double>& x) {
  std::vector<double> f;
  f.reserve(terms(x.size()));
  f.push_back(1);
  for (double xi : x) f.push_back(xi);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i; j < x.size(); ++j) f.push_back(x[i] * x[j]);
  return f;
}

QuadraticSurface::QuadraticSurface(const std::vector<std::vector<double>>& x,
                                   const std::vector<double>& y) {
  if (x.empty() || x.size() != y.size())
    throw std::invalid_argument("response surface: " + std::to_string(x.size()) + " points and " +
                                std::to_string(y.size()) + " values");
  d_ = x.front().size();
  const std::size_t p = terms(d_), n = x.size();
  if (n < p)
    throw std::invalid_argument("response surface: " + std::to_string(n) +
                                " observations cannot fit the " + std::to_string(p) +
                                " terms of a quadratic in " + std::to_string(d_) + " factors");
  Eigen::MatrixXd F(n, p);
  Eigen::VectorXd Y(n);
  for (std::size_t r = 0; r < n; ++r) {
    if (x[r].size() != d_)
      throw std::invalid_argument("response surface: points of different dimensions");
    const auto f = basis(x[r]);
    for (std::size_t k = 0; k < p; ++k) F(r, k) = f[k];
    Y(r) = y[r];
  }
  // Rank-revealing QR: a design that leaves a term undetermined is refused, not regularised.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(F);
  if (static_cast<std::size_t>(qr.rank()) < p)
    throw std::invalid_argument("response surface: the points determine only " +
                                std::to_string(qr.rank()) + " of the " + std::to_string(p) +
                                " terms (too few distinct points)");
  const Eigen::VectorXd b = qr.solve(Y);
  const Eigen::VectorXd res = Y - F * b;
  dof_ = n - p;
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const double s2 = dof_ > 0 ? res.squaredNorm() / static_cast<double>(dof_) : kNaN;
  s_ = std::sqrt(s2);
  const Eigen::MatrixXd inv = (F.transpose() * F)
                                  .ldlt()
                                  .solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p),
                                                                   static_cast<Eigen::Index>(p)));
  b_.assign(b.data(), b.data() + p);
  cov_.resize(p * p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j)
      cov_[i * p + j] = s2 * inv(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  // Pure error: rows at the same point.
  std::map<std::vector<double>, std::vector<double>> at;
  for (std::size_t r = 0; r < n; ++r) at[x[r]].push_back(y[r]);
  double ss = 0;
  std::size_t df = 0;
  for (const auto& [point, v] : at) {
    if (v.size() < 2) continue;
    double m = 0;
    for (double yi : v) m += yi;
    m /= static_cast<double>(v.size());
    for (double yi : v) ss += (yi - m) * (yi - m);
    df += v.size() - 1;
  }
  pure_ = df > 0 ? std::sqrt(ss / static_cast<double>(df)) : kNaN;
}

QuadraticSurface::Prediction QuadraticSurface::predict(const std::vector<double>& x) const {
  if (x.size() != d_)
    throw std::invalid_argument("response surface: a point of " + std::to_string(x.size()) +
                                " factors, the surface has " + std::to_string(d_));
  const auto f = basis(x);
  const std::size_t p = f.size();
  double mean = 0, var = 0;
  for (std::size_t i = 0; i < p; ++i) {
    mean += b_[i] * f[i];
    for (std::size_t j = 0; j < p; ++j) var += f[i] * cov_[i * p + j] * f[j];
  }
  return {mean, std::sqrt(std::max(var, 0.0))};
}

}  // namespace mushy::batch
