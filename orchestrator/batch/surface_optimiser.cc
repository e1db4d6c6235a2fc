#include "orchestrator/batch/surface_optimiser.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace mushy::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}
double normal_pdf(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
}

// Candidates per axis: fine in one or two factors, about 10^4 points in all beyond.
std::size_t lattice_steps(std::size_t d) {
  static constexpr std::size_t steps[] = {0, 201, 41, 21, 11, 7, 5};
  return steps[d];
}

// A standard normal draw, Box–Muller on the 64-bit Mersenne twister (whose sequence the C++
// standard fixes), so draws are the same with any standard library.
double standard_normal(std::mt19937_64& g) {
  const auto u = [&] { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; };
  return std::sqrt(-2 * std::log(u())) * std::cos(2 * M_PI * u());
}

// L with L L^T = covariance (terms x terms, row-major); a covariance that is singular to round-off
// gets a jitter on its diagonal.
Eigen::MatrixXd cholesky(const std::vector<double>& cov, std::size_t p) {
  Eigen::MatrixXd m(p, p);
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = 0; j < p; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = cov[i * p + j];
  if (!m.allFinite()) return Eigen::MatrixXd::Zero(p, p);
  const double jitter = 1e-12 * std::max(m.trace(), 1e-300);
  for (int k = 0; k < 4; ++k) {
    Eigen::LLT<Eigen::MatrixXd> llt(m);
    if (llt.info() == Eigen::Success) return llt.matrixL();
    m.diagonal().array() += jitter * std::pow(100.0, k);
  }
  return Eigen::MatrixXd::Zero(p, p);
}

std::vector<double> draw(const std::vector<double>& mean, const Eigen::MatrixXd& l,
                         std::mt19937_64& g) {
  const auto p = static_cast<Eigen::Index>(mean.size());
  Eigen::VectorXd z(p);
  for (Eigen::Index i = 0; i < p; ++i) z(i) = standard_normal(g);
  const Eigen::VectorXd dz = l * z;
  std::vector<double> b(mean);
  for (Eigen::Index i = 0; i < p; ++i) b[static_cast<std::size_t>(i)] += dz(i);
  return b;
}

// The objective on candidates 0..n-1: the least C(j) among those whose A(j) reaches the bound
// (all, without one), earlier on ties; none reaches it: the largest A(j).
template <class CropLoss, class Alignment>
std::size_t constrained_argmin(std::size_t n, CropLoss c, Alignment a,
                               std::optional<double> bound) {
  std::size_t best = 0;
  double best_c = 0, best_a = -std::numeric_limits<double>::infinity();
  bool feasible = false;
  for (std::size_t j = 0; j < n; ++j) {
    const double cj = c(j), aj = a(j);
    if ((!bound || aj >= *bound) && (!feasible || cj < best_c)) {
      feasible = true;
      best = j;
      best_c = cj;
    } else if (!feasible && aj > best_a) {
      best = j;
      best_a = aj;
    }
  }
  return best;
}

}  // namespace

std::size_t SurfaceOptimiser::design_size(std::size_t d) {
  return d == 1 ? 5 : (std::size_t{1} << d) + 2 * d + 1;
}

SurfaceOptimiser::SurfaceOptimiser(OptimiserSettings s) : s_(std::move(s)) {
  const std::size_t d = s_.dimension;
  if (d < 1 || d > 6)
    throw std::invalid_argument("optimise: " + std::to_string(d) +
                                " factors; the response surface takes 1 to 6");
  if (s_.budget == 0) s_.budget = design_size(d) + 5;
  if (s_.budget < design_size(d) + 1)
    throw std::invalid_argument("optimise: a budget of " + std::to_string(s_.budget) +
                                " conditions; " + std::to_string(d) + " factor(s) need at least " +
                                std::to_string(design_size(d) + 1) + " (the design's " +
                                std::to_string(design_size(d)) + " and a confirmation)");
  const std::size_t m = lattice_steps(d);
  std::size_t total = 1;
  for (std::size_t i = 0; i < d; ++i) total *= m;
  lattice_.reserve(total);
  for (std::size_t k = 0; k < total; ++k) {
    std::vector<double> x(d);
    std::size_t r = k;
    for (std::size_t i = d; i-- > 0;) {
      x[i] = -1 + 2 * static_cast<double>(r % m) / static_cast<double>(m - 1);
      r /= m;
    }
    lattice_.push_back(std::move(x));
  }
}

std::optional<SurfaceOptimiser::Fits> SurfaceOptimiser::fit() const {
  try {
    return Fits{QuadraticSurface(rows_, c_), QuadraticSurface(rows_, a_)};
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

bool SurfaceOptimiser::feasible_mean(const Fits& f, const std::vector<double>& x) const {
  return !s_.min_cropped_alignment || f.a.predict(x).mean >= *s_.min_cropped_alignment;
}

std::vector<double> SurfaceOptimiser::predicted_optimum(const Fits& f) const {
  return lattice_[constrained_argmin(
      lattice_.size(), [&](std::size_t j) { return f.c.predict(lattice_[j]).mean; },
      [&](std::size_t j) { return f.a.predict(lattice_[j]).mean; }, s_.min_cropped_alignment)];
}

std::vector<std::vector<double>> SurfaceOptimiser::ask() {
  confirming_ = false;
  const std::size_t d = s_.dimension;
  if (asked_ == 0) {
    std::vector<std::vector<double>> design;
    if (d == 1) {
      for (double x : {-1.0, -0.5, 0.0, 0.5, 1.0}) design.push_back({x});
    } else {
      for (std::size_t k = 0; k < (std::size_t{1} << d); ++k) {
        std::vector<double> x(d);
        for (std::size_t i = 0; i < d; ++i) x[i] = (k >> (d - 1 - i)) & 1 ? 1.0 : -1.0;
        design.push_back(x);
      }
      for (std::size_t i = 0; i < d; ++i)
        for (double v : {-1.0, 1.0}) {
          std::vector<double> x(d, 0.0);
          x[i] = v;
          design.push_back(x);
        }
      design.push_back(std::vector<double>(d, 0.0));
    }
    asked_ = design.size();
    return design;
  }
  if (asked_ >= s_.budget) return {};
  const auto f = fit();
  if (!f) return {};  // too many failed conditions to fit: the search stops
  ++asked_;
  if (asked_ == s_.budget) {
    confirming_ = true;
    return {predicted_optimum(*f)};
  }
  // The incumbent: the least predicted C at a point already run whose predicted A is feasible.
  std::optional<double> incumbent;
  for (const auto& x : told_)
    if (feasible_mean(*f, x)) {
      const double c = f->c.predict(x).mean;
      if (!incumbent || c < *incumbent) incumbent = c;
    }
  const auto* next = &lattice_.front();
  double best = -1;
  for (const auto& x : lattice_) {
    if (std::find(told_.begin(), told_.end(), x) != told_.end()) continue;
    double pf = 1;
    if (s_.min_cropped_alignment) {
      const auto pa = f->a.predict(x);
      const double se = std::isfinite(pa.se) && pa.se > 0 ? pa.se : 1e-12;
      pf = normal_cdf((pa.mean - *s_.min_cropped_alignment) / se);
    }
    double acquisition = pf;  // nothing feasible yet: find feasibility first
    if (incumbent) {
      const auto pc = f->c.predict(x);
      const double se = std::isfinite(pc.se) && pc.se > 0 ? pc.se : 1e-12;
      const double z = (*incumbent - pc.mean) / se;
      acquisition *= (*incumbent - pc.mean) * normal_cdf(z) + se * normal_pdf(z);
    }
    if (acquisition > best) {
      best = acquisition;
      next = &x;
    }
  }
  return {*next};
}

void SurfaceOptimiser::tell(const std::vector<double>& coded, const std::vector<double>& crop_loss,
                            const std::vector<double>& cropped_alignment) {
  if (coded.size() != s_.dimension || crop_loss.size() != cropped_alignment.size())
    throw std::invalid_argument("optimise: a point of " + std::to_string(coded.size()) +
                                " factors with " + std::to_string(crop_loss.size()) + " C and " +
                                std::to_string(cropped_alignment.size()) + " A values");
  if (std::find(told_.begin(), told_.end(), coded) != told_.end()) return;
  told_.push_back(coded);
  for (std::size_t k = 0; k < crop_loss.size(); ++k) {
    if (!std::isfinite(crop_loss[k]) || !std::isfinite(cropped_alignment[k])) continue;
    rows_.push_back(coded);
    c_.push_back(crop_loss[k]);
    a_.push_back(cropped_alignment[k]);
  }
}

std::optional<Optimum> SurfaceOptimiser::optimum() const {
  const auto f = fit();
  if (!f) return std::nullopt;
  Optimum o;
  o.coded = predicted_optimum(*f);
  const auto pc = f->c.predict(o.coded), pa = f->a.predict(o.coded);
  o.crop_loss = pc.mean;
  o.crop_loss_se = pc.se;
  o.cropped_alignment = pa.mean;
  o.cropped_alignment_se = pa.se;
  o.meets_bound = feasible_mean(*f, o.coded);
  o.crop_loss_residual_std = f->c.residual_std();
  o.crop_loss_pure_error_std = f->c.pure_error_std();
  o.cropped_alignment_residual_std = f->a.residual_std();
  o.cropped_alignment_pure_error_std = f->a.pure_error_std();
  o.observations = rows_.size();
  for (const auto& x : told_)
    if (std::find(rows_.begin(), rows_.end(), x) != rows_.end()) ++o.points;
  // The location's spread: the optimum of surfaces drawn from the coefficients' distribution.
  const std::size_t p = QuadraticSurface::terms(s_.dimension);
  const Eigen::MatrixXd lc = cholesky(f->c.covariance(), p), la = cholesky(f->a.covariance(), p);
  std::mt19937_64 g(s_.seed);
  std::vector<double> sum(s_.dimension, 0.0), sum2(s_.dimension, 0.0);
  std::vector<std::vector<double>> bases;
  bases.reserve(lattice_.size());
  for (const auto& x : lattice_) bases.push_back(QuadraticSurface::basis(x));
  const auto dot = [](const std::vector<double>& b, const std::vector<double>& f) {
    double y = 0;
    for (std::size_t t = 0; t < f.size(); ++t) y += b[t] * f[t];
    return y;
  };
  for (std::size_t k = 0; k < s_.draws; ++k) {
    const auto bc = draw(f->c.coefficients(), lc, g), ba = draw(f->a.coefficients(), la, g);
    const auto& best = lattice_[constrained_argmin(
        lattice_.size(), [&](std::size_t j) { return dot(bc, bases[j]); },
        [&](std::size_t j) { return dot(ba, bases[j]); }, s_.min_cropped_alignment)];
    for (std::size_t i = 0; i < s_.dimension; ++i) {
      sum[i] += best[i];
      sum2[i] += best[i] * best[i];
    }
  }
  const double n = static_cast<double>(s_.draws);
  o.coded_spread.resize(s_.dimension, kNaN);
  // The candidates' step adds its quantisation, step^2 / 12: a spread below it is not resolved.
  const double step = 2.0 / static_cast<double>(lattice_steps(s_.dimension) - 1);
  if (s_.draws > 1)
    for (std::size_t i = 0; i < s_.dimension; ++i)
      o.coded_spread[i] =
          std::sqrt(std::max(0.0, (sum2[i] - sum[i] * sum[i] / n) / (n - 1)) + step * step / 12);
  return o;
}

std::optional<SurfaceOptimiser::Profile> SurfaceOptimiser::profile(const std::vector<double>& at,
                                                                   std::size_t factor,
                                                                   std::size_t points) const {
  const auto f = fit();
  if (!f || at.size() != s_.dimension || factor >= s_.dimension || points < 2) return std::nullopt;
  Profile p;
  std::vector<double> x = at;
  for (std::size_t k = 0; k < points; ++k) {
    x[factor] = -1 + 2 * static_cast<double>(k) / static_cast<double>(points - 1);
    const auto c = f->c.predict(x), a = f->a.predict(x);
    p.coded.push_back(x[factor]);
    p.crop_loss.push_back(c.mean);
    p.crop_loss_se.push_back(c.se);
    p.cropped_alignment.push_back(a.mean);
    p.cropped_alignment_se.push_back(a.se);
  }
  return p;
}

}  // namespace mushy::batch
