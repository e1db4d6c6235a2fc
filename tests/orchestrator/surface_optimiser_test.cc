// The `optimise` strategy's parts: the quadratic response surface against exact and analytic
// answers, and the search against synthetic objectives with a known optimum (noisy, with an
// interaction one factor at a time misses, with a binding alignment bound).
#include "orchestrator/batch/surface_optimiser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "orchestrator/batch/response_surface.h"
#include "orchestrator/batch/sweep_analysis.h"

namespace mushy::batch {
namespace {

using Point = std::vector<double>;
using Objective = std::function<double(const Point&)>;

// Seeded noise, fixed across standard libraries (Box–Muller on the fixed Mersenne twister).
class Noise {
 public:
  explicit Noise(uint64_t seed) : g_(seed) {}
  double operator()(double sigma) {
    const auto u = [&] { return (static_cast<double>(g_() >> 11) + 0.5) * 0x1.0p-53; };
    return sigma * std::sqrt(-2 * std::log(u())) * std::cos(2 * M_PI * u());
  }

 private:
  std::mt19937_64 g_;
};

// Runs the optimiser to its budget on C and A with seeds noisy evaluations per point.
Optimum search(OptimiserSettings s, const Objective& c, const Objective& a, double sigma,
               std::size_t seeds, std::size_t* evaluated = nullptr) {
  SurfaceOptimiser opt(s);
  Noise noise(7);
  std::size_t n = 0;
  for (auto points = opt.ask(); !points.empty(); points = opt.ask())
    for (const auto& x : points) {
      std::vector<double> cs, as;
      for (std::size_t k = 0; k < seeds; ++k) {
        cs.push_back(c(x) + noise(sigma));
        as.push_back(a(x) + noise(sigma));
      }
      opt.tell(x, cs, as);
      ++n;
    }
  if (evaluated) *evaluated = n;
  const auto o = opt.optimum();
  EXPECT_TRUE(o.has_value());
  return *o;
}

TEST(ResponseSurface, RecoversAQuadraticWithInteractionExactly) {
  const auto f = [](const Point& x) {
    return 0.3 - 0.2 * x[0] + 0.1 * x[1] + 0.5 * x[0] * x[0] - 0.25 * x[0] * x[1] +
           0.7 * x[1] * x[1];
  };
  std::vector<Point> x;
  std::vector<double> y;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) {
      x.push_back({a, b});
      y.push_back(f({a, b}));
    }
  const QuadraticSurface s(x, y);
  const std::vector<double> expected = {0.3, -0.2, 0.1, 0.5, -0.25, 0.7};
  ASSERT_EQ(s.coefficients().size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(s.coefficients()[k], expected[k], 1e-13) << k;
  EXPECT_NEAR(s.predict({0.37, -0.81}).mean, f({0.37, -0.81}), 1e-13);
  EXPECT_LT(s.residual_std(), 1e-12);
  EXPECT_EQ(s.residual_dof(), 3u);
}

TEST(ResponseSurface, StandardErrorAtASaturatedDesignIsTheReplicatesOwn) {
  // Three distinct points for three terms: the fit passes through each point's mean, so the
  // prediction there is that mean, its se s / sqrt(replicates), s the replicates' pooled spread.
  const std::vector<Point> x = {{-1}, {-1}, {0}, {0}, {0}, {1}, {1}};
  const std::vector<double> y = {1.0, 1.2, 0.1, 0.4, 0.25, 0.9, 0.7};
  const QuadraticSurface s(x, y);
  const double pooled =
      std::sqrt((2 * 0.1 * 0.1 + (0.15 * 0.15 + 0.15 * 0.15 + 0.0) + 2 * 0.1 * 0.1) / 4);
  EXPECT_NEAR(s.pure_error_std(), pooled, 1e-12);
  EXPECT_NEAR(s.residual_std(), pooled, 1e-12);
  EXPECT_NEAR(s.predict({0}).mean, 0.25, 1e-12);
  EXPECT_NEAR(s.predict({0}).se, pooled / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(s.predict({-1}).se, pooled / std::sqrt(2.0), 1e-12);
}

TEST(ResponseSurface, RefusesPointsThatCannotDetermineIt) {
  // Two distinct points, repeated, cannot fix a quadratic in one factor.
  const std::vector<Point> x = {{-1}, {-1}, {1}, {1}};
  EXPECT_THROW(QuadraticSurface(x, {1, 2, 3, 4}), std::invalid_argument);
  EXPECT_THROW(QuadraticSurface({{0}}, {1}), std::invalid_argument);
}

TEST(SurfaceOptimiser, FindsTheOptimumOfANoisyObjective) {
  // True optimum (0.4, -0.3), C = 0.1 there; seed noise 0.01 against a range of ~0.4 in C.
  const auto c = [](const Point& x) {
    const double u = x[0] - 0.4, v = x[1] + 0.3;
    return 0.1 + 0.3 * u * u + 0.2 * v * v + 0.1 * u * v;
  };
  const auto a = [](const Point&) { return 0.95; };
  OptimiserSettings s;
  s.dimension = 2;
  s.min_cropped_alignment = 0.9;
  s.budget = 14;  // the design's 9, four searched, one confirmation
  std::size_t evaluated = 0;
  const Optimum o = search(s, c, a, 0.01, 3, &evaluated);
  EXPECT_EQ(evaluated, 14u);
  EXPECT_NEAR(o.coded[0], 0.4, 0.1);
  EXPECT_NEAR(o.coded[1], -0.3, 0.1);
  EXPECT_NEAR(o.crop_loss, 0.1, 3 * o.crop_loss_se + 1e-3);
  EXPECT_TRUE(o.meets_bound);
  // The fits see the seed noise: their residual is that of the seeds (0.01).
  EXPECT_NEAR(o.crop_loss_pure_error_std, 0.01, 0.004);
  EXPECT_NEAR(o.crop_loss_residual_std, 0.01, 0.004);
  // The location's spread is small against the range here...
  EXPECT_LT(o.coded_spread[0], 0.2);
  EXPECT_LT(o.coded_spread[1], 0.2);
}

TEST(SurfaceOptimiser, AFlatObjectiveSaysItsOptimumIsNotResolved) {
  // ...and large where C does not depend on the factor: the draws of the fit put its least
  // point anywhere along it.
  const auto c = [](const Point& x) { return 0.1 + 0.2 * x[0] * x[0]; };  // flat in x[1]
  const auto a = [](const Point&) { return 0.95; };
  OptimiserSettings s;
  s.dimension = 2;
  s.budget = 14;
  const Optimum o = search(s, c, a, 0.01, 3);
  EXPECT_NEAR(o.coded[0], 0.0, 0.15);
  EXPECT_LT(o.coded_spread[0], 0.05);
  EXPECT_GT(o.coded_spread[1], 0.15);
  EXPECT_GT(o.coded_spread[1], 5 * o.coded_spread[0]);
}

TEST(SurfaceOptimiser, BeatsOneFactorAtATimeOnAnObjectiveWithInteraction) {
  // C = (x - y)^2 + 0.2 (x + y - 1)^2: least at x = y = 0.5, a valley across the axes.
  const auto c = [](const Point& x) {
    return (x[0] - x[1]) * (x[0] - x[1]) + 0.2 * (x[0] + x[1] - 1) * (x[0] + x[1] - 1);
  };
  const auto a = [](const Point&) { return 0.95; };
  // One factor at a time (the thesis's procedure, `one-factor`), from the centre, five levels
  // each, chosen by the same objective: ten conditions.
  const std::vector<double> levels = {-1, -0.5, 0, 0.5, 1};
  const auto stage = [&](std::function<Point(double)> at) {
    std::vector<ConditionStats> st;
    std::vector<std::size_t> all;
    for (double l : levels) {
      ConditionStats s;
      s.runs = s.completed = 1;
      s.crop_loss = c(at(l));
      s.cropped_alignment = 0.95;
      all.push_back(st.size());
      st.push_back(s);
    }
    return levels[*choose_best(st, all, 0.9).index];
  };
  const double x = stage([](double l) { return Point{l, 0}; });
  const double y = stage([&](double l) { return Point{x, l}; });
  const double ofat = c({x, y});
  // The search with the same ten conditions: the design's nine and its confirmation.
  OptimiserSettings s;
  s.dimension = 2;
  s.min_cropped_alignment = 0.9;
  s.budget = 10;
  const Optimum o = search(s, c, a, 0.005, 1);
  const double found = c(o.coded);
  EXPECT_NEAR(ofat, 0.2, 1e-12);  // stuck at the centre: each factor alone cannot go down
  EXPECT_LT(found, 0.02);
  EXPECT_LT(found, ofat - 0.15);
}

TEST(SurfaceOptimiser, KeepsToTheAlignmentBound) {
  // C least at x = 0, but A reaches 0.9 only from x = 0.5.
  const auto c = [](const Point& x) { return 0.05 + 0.2 * x[0] * x[0]; };
  const auto a = [](const Point& x) { return 0.85 + 0.1 * x[0]; };
  OptimiserSettings s;
  s.dimension = 1;
  s.min_cropped_alignment = 0.9;
  const Optimum o = search(s, c, a, 0.002, 3);
  EXPECT_TRUE(o.meets_bound);
  EXPECT_NEAR(o.coded[0], 0.5, 0.06);
  EXPECT_GE(o.cropped_alignment, 0.9);
  // A bound no point reaches: the best aligned end, flagged.
  s.min_cropped_alignment = 0.99;
  const Optimum none = search(s, c, a, 0.002, 3);
  EXPECT_FALSE(none.meets_bound);
  EXPECT_NEAR(none.coded[0], 1.0, 1e-12);
}

TEST(SurfaceOptimiser, SameDataSameOptimumAndBadSettingsNamed) {
  const auto c = [](const Point& x) { return 0.1 + (x[0] - 0.2) * (x[0] - 0.2); };
  const auto a = [](const Point&) { return 1.0; };
  OptimiserSettings s;
  s.dimension = 1;
  const Optimum first = search(s, c, a, 0.01, 2), second = search(s, c, a, 0.01, 2);
  EXPECT_EQ(first.coded, second.coded);
  EXPECT_EQ(first.coded_spread, second.coded_spread);
  s.budget = 5;  // the design alone: no confirmation
  try {
    SurfaceOptimiser bad(s);
    FAIL() << "a budget below the design's size was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 6"), std::string::npos) << e.what();
  }
  s.dimension = 7;
  EXPECT_THROW(SurfaceOptimiser{s}, std::invalid_argument);
}

TEST(SurfaceOptimiser, AFailedConditionIsLeftOutAndAPointToldTwiceCountsOnce) {
  OptimiserSettings s;
  s.dimension = 1;
  SurfaceOptimiser opt(s);
  const auto design = opt.ask();
  ASSERT_EQ(design.size(), 5u);
  for (std::size_t k = 0; k < design.size(); ++k) {
    const double x = design[k][0];
    if (k == 2) {
      opt.tell(design[k], {}, {});  // no seed completed
      continue;
    }
    opt.tell(design[k], {x * x, x * x + 0.01}, {1, 1});
  }
  opt.tell(design[0], {5, 5}, {1, 1});  // again: ignored
  const auto o = opt.optimum();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->points, 4u);
  EXPECT_EQ(o->observations, 8u);
  EXPECT_NEAR(o->coded[0], 0.0, 0.02);
}

}  // namespace
}  // namespace mushy::batch
