// Initial disposition: random placement in the cavity and relaxation until stable.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::box;
using testing::thesis_params;

EngineParams packing_params(std::uint32_t n, double psi, double alpha) {
  EngineParams p = thesis_params();
  p.count = n;
  p.solid_fraction = psi;
  p.aspect_ratio = alpha;
  p.safety = 0.3;
  return p;
}

// A packing that leaves grains outside the cavity is a NumericalError naming how many and the keys.
void expect_pushed_out(const EngineParams& p, const std::vector<Vec2>& cavity,
                       const std::string& how_many) {
  Engine e(p);
  try {
    const PackingResult r = e.pack(cavity);
    ADD_FAILURE() << "packed: converged " << r.converged << ", max overlap " << r.max_overlap;
  } catch (const NumericalError& x) {
    const std::string what = x.what();
    EXPECT_NE(what.find(how_many + " ended outside the cavity"), std::string::npos) << what;
    EXPECT_NE(what.find("grains.solid_fraction"), std::string::npos) << what;
  }
}

// The area of the union of the grains inside the w × h box at the origin's bottom centre, by
// one uniformly jittered sample per cell of an n × n grid (fixed seed): a point in two grains
// counts once. Stratified, so its variance is below plain Monte Carlo's ψ(1 − ψ)/n².
double sampled_union_fraction(const Particles& p, double w, double h, int n) {
  std::vector<char> hit(static_cast<std::size_t>(n) * n, 0);
  std::vector<double> jx(hit.size()), jy(hit.size());
  std::mt19937_64 rng(20261219);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t c = 0; c < hit.size(); ++c) jx[c] = u(rng), jy[c] = u(rng);
  const double dx = w / n, dy = h / n, x0 = -w / 2;
  for (std::size_t g = 0; g < p.size(); ++g) {
    const double ca = std::cos(p.angle[g]), sa = std::sin(p.angle[g]);
    // Cells whose box can hold a point of the grain: the ellipse lies within radius a.
    const int i0 = std::max(0, static_cast<int>((p.x[g] - p.a[g] - x0) / dx) - 1);
    const int i1 = std::min(n - 1, static_cast<int>((p.x[g] + p.a[g] - x0) / dx) + 1);
    const int j0 = std::max(0, static_cast<int>((p.y[g] - p.a[g]) / dy) - 1);
    const int j1 = std::min(n - 1, static_cast<int>((p.y[g] + p.a[g]) / dy) + 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const std::size_t c = static_cast<std::size_t>(j) * n + i;
        const double ex = x0 + (i + jx[c]) * dx - p.x[g], ey = (j + jy[c]) * dy - p.y[g];
        const double along = (ex * ca + ey * sa) / p.a[g], across = (-ex * sa + ey * ca) / p.b[g];
        if (along * along + across * across <= 1.0) hit[c] = 1;
      }
  }
  return static_cast<double>(std::count(hit.begin(), hit.end(), 1)) / hit.size();
}

// ψ is set by sizing the grains (Σ π a b / cavity area = target holds by construction), so the
// packing is checked by measuring the area the grains really cover inside the cavity. That
// union is below Σ π a b by the pair lenses and by what sticks out through the walls. A lens of
// overlap depth δ between boundaries of curvature radius ≤ R = a²/b is two caps of area
// ≤ (4/3) √(2 R δ) δ each; Σ δ^{3/2} ≤ √δ_max Σ δ bounds the pairs by their mean overlap.
TEST(Packing, ReachesTheTargetSolidFractionWithoutOverlapBelowJamming) {
  const double side = 6e-3, psi = 0.80, alpha = 2.0;
  Engine e(packing_params(300, psi, alpha));
  const PackingResult r = e.pack(box(side, side));
  EXPECT_TRUE(r.converged) << "residual " << r.residual_force;
  EXPECT_LT(r.max_overlap, 0.02);  // of the minor semi-axis
  // Every grain ends inside the cavity.
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_TRUE(e.wall().contains({p.x[i], p.y[i]}));

  const int n = 1500;
  const double sampled = sampled_union_fraction(p, side, side, n);
  const double sigma = std::sqrt(psi * (1 - psi)) / n;
  const Measures2D m = e.measure();
  double b = 0.0, grains = 0.0;  // the largest minor semi-axis; the grains' total area
  for (std::size_t i = 0; i < p.size(); ++i)
    b = std::max(b, p.b[i]), grains += std::numbers::pi * p.a[i] * p.b[i];
  const double cap = 4.0 / 3.0 * std::sqrt(2.0 * alpha * alpha * b * b);  // × δ^{3/2}
  const double pairs =
      2.0 * cap * std::pow(b, 1.5) * std::sqrt(r.max_overlap) * r.mean_overlap * m.contacts;
  const double walls = cap * std::pow(r.max_overlap * b, 1.5) * m.wall_contacts;
  const double lost = psi * (pairs + walls) / grains;  // as a solid fraction
  EXPECT_LE(sampled, psi + 4.0 * sigma);
  EXPECT_GE(sampled, psi - lost - 4.0 * sigma);
  RecordProperty("sampled_solid_fraction", std::to_string(sampled));
  RecordProperty("sampling_sigma", std::to_string(sigma));
  RecordProperty("overlap_loss_bound", std::to_string(lost));
  std::printf(
      "sampled psi %.6f (target %.2f), 4 sigma %.2e, overlap loss <= %.2e, contacts %u "
      "+ %u walls, mean overlap %.2e, max %.2e\n",
      sampled, psi, 4 * sigma, lost, m.contacts, m.wall_contacts, r.mean_overlap, r.max_overlap);
}

// Where the thesis's procedure could not settle: ψ = 87 %, α = 2.9.
// The thesis's densest, longest grains (200 at psi = 87 %, alpha = 2.9): the relaxation pushes 73
// of them out of the box (issue 14; not only through its corners: docs/accuracy.md). This test
// passed on the overlap of those left inside ("converged", max overlap < 0.25); such a packing is
// now refused, naming the keys. When the wall holds, this is to be the test it was: converged,
// psi, max overlap below 0.25.
TEST(Packing, LongGrainsPushedOutOfTheCavityAtHighSolidFractionAreRefused) {
  expect_pushed_out(packing_params(200, 0.87, 2.9), box(6e-3, 6e-3), "73 of 200 grains");
}

TEST(Packing, OrientationsStayRandom) {
  // 2000 grains at the default case's ψ and α: A within 4σ of 2/π (σ of the mean ≈ 0.0069).
  Engine e(packing_params(2000, 0.80, 2.0));
  const PackingResult r = e.pack(box(1.4e-2, 1.4e-2));
  EXPECT_NEAR(r.alignment, 2 / std::numbers::pi, 4 * 0.308 / std::sqrt(2000.0));
}

TEST(Packing, SameSeedSameGrainsOtherSeedOtherGrains) {
  auto run = [](std::uint64_t seed) {
    EngineParams p = packing_params(60, 0.7, 2.0);
    p.seed = seed;
    Engine e(p);
    e.pack(box(3e-3, 3e-3));
    return e.particles();
  };
  const Particles a = run(5), b = run(5), c = run(6);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.angle, b.angle);
  EXPECT_NE(a.x, c.x);
}

// The thesis's method (full size at once, velocities zeroed every 50 steps) at 65 %: one grain
// of 100 leaves through a corner (edges extended past convex corners keep it in); this test passed
// on the 99 inside. Refused now.
TEST(Packing, ThesisQuenchMethodAtModerateFractionPushesAGrainOutAndIsRefused) {
  EngineParams p = packing_params(100, 0.65, 2.0);
  p.packing = PackingMethod::kRandomRelax;
  p.packing_max_steps = 400000;
  expect_pushed_out(p, box(4e-3, 4e-3), "1 of 100 grains");
}

// packing.quench_interval reaches the 2D quench: the residual is looked at only on the
// interval's multiples, so the steps taken are one of them, and another interval relaxes
// another way (it was a constant 50 in the 2D engine once, whatever the case said).
TEST(Packing, TheQuenchIntervalSetsWhenVelocitiesAreReset) {
  EngineParams p = packing_params(60, 0.6, 2.0);
  p.packing = PackingMethod::kRandomRelax;
  p.packing_max_steps = 400000;
  std::uint64_t steps[2] = {0, 0};
  const std::uint32_t intervals[2] = {50, 37};
  for (int k = 0; k < 2; ++k) {
    p.quench_interval = intervals[k];
    Engine e(p);
    const PackingResult r = e.pack(box(4e-3, 4e-3));
    ASSERT_TRUE(r.converged) << "interval " << intervals[k] << ", residual " << r.residual_force;
    steps[k] = r.steps;
    EXPECT_EQ(r.steps % intervals[k], 0u) << "interval " << intervals[k];
  }
  EXPECT_NE(steps[0], steps[1]);
  p.quench_interval = 0;
  EXPECT_THROW(Engine{p}, std::invalid_argument);
}

std::string refusal(const EngineParams& p) {
  try {
    Engine e(p);
  } catch (const std::invalid_argument& x) {
    return x.what();
  }
  return "accepted";
}

// Issue 17: 4294967295 growth stages made stages + 1 wrap to 0 (SIGFPE in the schedule); the
// engine takes the schema's range [1, 1000]. And "95 %" as a case reads it, 95 × 0.01 =
// 0.9500000000000001, passes validate, so the engine's bound 0.95 must take it too.
TEST(Packing, GrowthStagesAndSolidFractionAreTakenInTheSchemasRanges) {
  EngineParams p = packing_params(10, 0.5, 2.0);
  p.packing_stages = 4294967295u;
  EXPECT_EQ(refusal(p), "packing.growth_stages = 4294967295: must be in [1, 1000]");
  p.packing_stages = 0;
  EXPECT_EQ(refusal(p), "packing.growth_stages = 0: must be in [1, 1000]");
  p.packing_stages = 1000;
  EXPECT_EQ(refusal(p), "accepted");
  p.solid_fraction = 95 * 0.01;
  ASSERT_GT(p.solid_fraction, 0.95);  // the float noise this is about
  EXPECT_EQ(refusal(p), "accepted");
  p.solid_fraction = 95.1 * 0.01;
  EXPECT_NE(refusal(p).find("grains.solid_fraction = 0.951: must be in (0, 0.95]"),
            std::string::npos)
      << refusal(p);
}

TEST(Packing, RejectsACavityTooSmallForTheGrains) {
  EngineParams p = packing_params(10, 0.5, 2.0);
  Engine e(p);
  // A sliver 100 times wider than high: the minor semi-axis does not fit inside its height.
  EXPECT_THROW(e.pack(box(1e-2, 2e-5)), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::dem
