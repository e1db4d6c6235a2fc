// The safeguarded Newton iteration on the Perram–Wertheim function (shapes/pw_newton.h) on its
// own: two discs, whose maximiser is known in closed form, and a forced bisection.
#include "dem_service/shapes/pw_newton.h"

#include <gtest/gtest.h>

#include <limits>

namespace mushy::dem {
namespace {

// Discs of radii a and b at distance d: C(λ) = q(λ) I, q = (1−λ)a² + λb², so g = d²/q and
// F = λ(1−λ) d²/q is maximal at λ* = a/(a+b).
struct TwoDiscs {
  double a, b, d;
  int calls = 0;
  PwPencilValues operator()(double lambda) {
    ++calls;
    const double q = (1.0 - lambda) * a * a + lambda * b * b, dq = b * b - a * a;
    return {d * d / q, -d * d * dq / (q * q), 2.0 * d * d * dq * dq / (q * q * q)};
  }
};

TEST(PwNewton, FindsTheDiscsMaximiserFromAnyStart) {
  for (const double start : {1e-3, 0.1, 0.25, 0.5, 0.9, 0.999}) {
    TwoDiscs discs{1.0, 3.0, 5.0};
    const PwNewtonResult r = maximise_perram_wertheim(start, GeometryOptions{}, discs);
    EXPECT_TRUE(r.converged) << start;
    EXPECT_NEAR(r.lambda, 0.25, 1e-9) << start;
    EXPECT_LE(r.iterations, 20) << start;
    EXPECT_EQ(discs.calls, r.iterations) << start;  // one evaluation per iteration
  }
}

TEST(PwNewton, StartAtTheAnswerAcceptsTheFirstNewtonStep) {
  TwoDiscs discs{2.0, 2.0, 3.0};  // equal discs: λ* = 1/2
  const PwNewtonResult r = maximise_perram_wertheim(0.5, GeometryOptions{}, discs);
  EXPECT_TRUE(r.converged);
  EXPECT_TRUE(r.newton_accepted);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_DOUBLE_EQ(r.lambda, 0.5);
}

TEST(PwNewton, NoIterationsLeavesTheStart) {
  TwoDiscs discs{1.0, 3.0, 5.0};
  GeometryOptions opt;
  opt.max_iterations = 0;
  const PwNewtonResult r = maximise_perram_wertheim(0.7, opt, discs);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.lambda, 0.7);
  EXPECT_EQ(discs.calls, 0);
}

// F'' >= 0 everywhere (not a Perram–Wertheim pencil): every step is a bisection of the bracket
// by the sign of F' = 1 − 2λ, which still ends at its root.
TEST(PwNewton, BisectsWhenNewtonCannotStep) {
  int calls = 0;
  const PwNewtonResult r = maximise_perram_wertheim(0.1, GeometryOptions{}, [&](double) {
    ++calls;
    return PwPencilValues{1.0, 0.0, 1e3};
  });
  EXPECT_TRUE(r.converged);
  EXPECT_FALSE(r.newton_accepted);
  EXPECT_NEAR(r.lambda, 0.5, 1e-9);
  EXPECT_GT(calls, 25);  // bisection from [0, 1] to 1e-10 takes ~34 halvings
}

TEST(PwNewton, WarmLambdaMustLieInsideTheInterval) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const double w : {0.0, 1.0, -0.5, 1.5, nan}) EXPECT_FALSE(usable_warm_lambda(&w)) << w;
  const double ok = 0.3;
  EXPECT_TRUE(usable_warm_lambda(&ok));
  EXPECT_FALSE(usable_warm_lambda(nullptr));
}

}  // namespace
}  // namespace mushy::dem
