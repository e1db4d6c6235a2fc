// The pressure updates of implicit coupling on fixed-point problems with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "orchestrator/coupling/aitken_relaxation.h"
#include "orchestrator/coupling/constant_relaxation.h"
#include "orchestrator/coupling/iqn_ils.h"
#include "orchestrator/setup/case_setup.h"

namespace mushy::orchestrator {
namespace {

using Map = std::function<std::vector<double>(const std::vector<double>&)>;

// Iterates x ← update(x, H(x)) until max |H(x) − x| < tol; returns the iterates taken (H
// evaluations), or -1 when it did not converge in max_it.
int solve(PressureUpdate& u, const Map& H, std::vector<double>& x, double tol, int max_it) {
  u.begin_increment();
  for (int it = 1; it <= max_it; ++it) {
    const auto y = H(x);
    double r = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) r = std::max(r, std::abs(y[i] - x[i]));
    if (r < tol) return it;
    x = u.next(x, y);
  }
  return -1;
}

// The scalar problem of a stiff liquid against a viscous capsule: H(p) = p0 − s (p − p_hold),
// s = K Δt / ((1 − φ) μ) ≫ 1 (models the kinematic backend with the DEM's bulk response).
Map stiff_scalar(double s) {
  return [s](const std::vector<double>& p) { return std::vector<double>{5e6 - s * (p[0] - 2e7)}; };
}

double fixed_point(double s) {
  return (5e6 + s * 2e7) / (1 + s);
}

TEST(PressureUpdate, ConstantRelaxationConvergesOnlyBelowItsStabilityLimit) {
  // x ← x + ω (H(x) − x) contracts by |1 − ω (1 + s)|.
  const double s = 3.0;
  ConstantRelaxation stable(0.2), unstable(0.6);
  std::vector<double> x{0.0};
  const int n = solve(stable, stiff_scalar(s), x, 1.0, 200);
  ASSERT_GT(n, 0);
  EXPECT_NEAR(x[0], fixed_point(s), 1.0);
  // Error after n evaluations ~ 0.2^n × the first residual: log(1e-7)/log(0.2) ≈ 10 to 13.
  EXPECT_GE(n, 9);
  x = {0.0};
  EXPECT_EQ(solve(unstable, stiff_scalar(s), x, 1.0, 200), -1);  // |1 − 2.4| > 1
}

TEST(PressureUpdate, AitkenIsTheSecantMethodAndSolvesAnAffineScalarMapInThreeIterates) {
  for (double s : {0.5, 3.0, 100.0}) {
    AitkenRelaxation a(0.2);  // 0.2 alone diverges for s = 100
    std::vector<double> x{0.0};
    const int n = solve(a, stiff_scalar(s), x, 1e-3, 50);
    EXPECT_EQ(n, 3) << "s = " << s;  // guess, relaxed step, exact secant step
    EXPECT_NEAR(x[0], fixed_point(s), 1e-3);
  }
}

TEST(PressureUpdate, IqnIlsSolvesAnAffineMapOfNPressuresInAtMostNPlusTwoIterates) {
  // H(x) = A x + b with A coupled and strongly expansive (|eigenvalues| up to ~8).
  const int n = 6;
  std::vector<std::vector<double>> A(n, std::vector<double>(n));
  std::vector<double> b(n);
  for (int i = 0; i < n; ++i) {
    b[i] = 1e6 * (i + 1);
    for (int j = 0; j < n; ++j)
      A[i][j] =
          (i == j ? -4.0 : 0.0) + (j == (i + 1) % n ? -2.0 : 0.0) + 0.1 * std::sin(1.0 + i * n + j);
  }
  const Map H = [&](const std::vector<double>& x) {
    std::vector<double> y = b;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) y[i] += A[i][j] * x[j];
    return y;
  };
  IqnIls q(0.1, 0);
  std::vector<double> x(n, 0.0);
  const int it = solve(q, H, x, 1e-2, 50);
  ASSERT_GT(it, 0);
  EXPECT_LE(it, n + 2);  // n + 1 updates, the last evaluation confirming
  const auto y = H(x);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(y[i], x[i], 1e-2);
  // Constant relaxation with the same first step does not converge on this map at all.
  ConstantRelaxation c(0.1);
  std::vector<double> x2(n, 0.0);
  EXPECT_EQ(solve(c, H, x2, 1e-2, 50), -1);
}

TEST(PressureUpdate, IqnIlsReusesEarlierIncrementsAndFiltersDependentColumns) {
  // The same affine map in two increments: with reuse the second starts from the first's
  // Jacobian and needs fewer iterates; duplicate columns are filtered, not a singular solve.
  const Map H = [](const std::vector<double>& x) {
    return std::vector<double>{1e6 - 5.0 * x[0] + x[1], 2e6 + 0.5 * x[0] - 6.0 * x[1]};
  };
  IqnIls fresh(0.1, 0), reuse(0.1, 1);
  std::vector<double> x{0.0, 0.0}, xr{0.0, 0.0};
  const int first = solve(reuse, H, xr, 1e-3, 50);
  solve(fresh, H, x, 1e-3, 50);
  xr = {1e5, -1e5};
  x = {1e5, -1e5};
  const int again_fresh = solve(fresh, H, x, 1e-3, 50);
  const int again_reused = solve(reuse, H, xr, 1e-3, 50);
  ASSERT_GT(first, 0);
  ASSERT_GT(again_reused, 0);
  EXPECT_LT(again_reused, again_fresh);

  // Exactly dependent columns: six pressures whose residuals all lie in span{a, b}, the
  // iterate held at x0. Every new column V_k = r_k − r_{k−1} is in that plane, so V has rank 2
  // however many columns there are; the cap (6 pressures) never binds. The filter must keep 2,
  // and since r_k ∈ range V the least squares is exact: x_{k+1} = y_k + V c = x0 + r_k − r_k.
  const int n = 6;
  std::vector<double> a(n), b(n), x0(n);
  for (int i = 0; i < n; ++i) {
    a[i] = 1e5 * std::cos(0.7 * i + 0.3);
    b[i] = 1e5 * std::sin(1.3 * i * i + 0.1);
    x0[i] = 2e7 + 1e5 * i;
  }
  auto residual = [&](int k) {  // coefficients chosen so that no two differences are parallel
    const double alpha = 1.0 / (k + 1.3), beta = 0.37 * k * k - 0.9 * k + 0.2;
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) r[i] = alpha * a[i] + beta * b[i];
    return r;
  };
  for (const int kept_increments : {0, 2}) {
    IqnIls dep(0.1, kept_increments);
    for (int inc = 0; inc < 2; ++inc) {
      dep.begin_increment();
      for (int k = 0; k < 6; ++k) {
        const auto r = residual(k + 3 * inc);
        std::vector<double> y(n);
        for (int i = 0; i < n; ++i) y[i] = x0[i] + r[i];
        const auto next = dep.next(x0, y);
        // Candidate columns: k of this increment, plus 5 kept from the first with reuse.
        const int candidates = k + (inc == 1 && kept_increments > 0 ? 5 : 0);
        EXPECT_EQ(dep.columns(), std::min(candidates, 2))
            << "increment " << inc << " iterate " << k << " of " << candidates << " columns";
        if (candidates < 2) continue;  // rank 1: the step is not exact yet
        for (int i = 0; i < n; ++i)
          EXPECT_NEAR(next[i], x0[i], 1e-6 * 1e5) << "increment " << inc << " iterate " << k;
      }
    }
  }
}

TEST(PressureUpdate, FactoryNamesTheAllowedValues) {
  CouplingSettings s;
  for (const char* name : {"constant", "aitken", "iqn-ils"}) {
    s.acceleration = name;
    EXPECT_EQ(make_pressure_update(s)->name(), name);
  }
  s.acceleration = "anderson";
  try {
    make_pressure_update(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("allowed are constant, aitken, iqn-ils"),
              std::string::npos);
  }
}

}  // namespace
}  // namespace mushy::orchestrator
