// A quadratic response surface over coded factors x in [-1, 1]^d,
//   y(x) = b0 + sum_i b_i x_i + sum_{i<=j} b_ij x_i x_j,
// fitted by least squares to replicated observations (a condition's seeds are separate rows), with
// the standard error of its mean prediction, se(x)^2 = s^2 f(x)^T (F^T F)^-1 f(x), s^2 the
// residual mean square (Box & Draper, Response Surfaces, Mixtures and Ridge Analyses, 2007, ch. 3).
// Eigen stays in the .cc: callers see plain vectors.
#pragma once

#include <cstddef>
#include <vector>

namespace mushy::batch {

class QuadraticSurface {
 public:
  // The number of coefficients in d factors: 1 + d + d(d+1)/2.
  static std::size_t terms(std::size_t d);
  // The basis f(x) in the coefficients' order (1, x_i, then x_i x_j with i <= j).
  static std::vector<double> basis(const std::vector<double>& x);

  // Throws std::invalid_argument when the rows are not all of one dimension, or the points do
  // not determine the surface (fewer rows than terms, or a design of rank below the terms).
  QuadraticSurface(const std::vector<std::vector<double>>& x, const std::vector<double>& y);

  struct Prediction {
    double mean, se;  // se is NaN without residual degrees of freedom
  };
  Prediction predict(const std::vector<double>& x) const;

  std::size_t dimension() const { return d_; }
  const std::vector<double>& coefficients() const { return b_; }
  // s^2 (F^T F)^-1, row-major terms x terms: the coefficients' covariance.
  const std::vector<double>& covariance() const { return cov_; }
  // s, with n - terms degrees of freedom (NaN with none).
  double residual_std() const { return s_; }
  std::size_t residual_dof() const { return dof_; }
  // The spread of repeated rows about their point's mean (pooled; NaN without repeats): what the
  // seeds alone scatter. residual_std() well above it is lack of fit of the quadratic.
  double pure_error_std() const { return pure_; }

 private:
  std::size_t d_ = 0, dof_ = 0;
  std::vector<double> b_, cov_;
  double s_ = 0, pure_ = 0;
};

}  // namespace mushy::batch
