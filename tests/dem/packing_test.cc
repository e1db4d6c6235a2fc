// Initial disposition: random placement in the cavity and relaxation until stable.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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

TEST(Packing, ReachesTheTargetSolidFractionWithoutOverlapBelowJamming) {
  Engine e(packing_params(300, 0.80, 2.0));
  const PackingResult r = e.pack(box(6e-3, 6e-3));
  EXPECT_TRUE(r.converged) << "residual " << r.residual_force;
  EXPECT_NEAR(r.solid_fraction, 0.80, 1e-9);
  EXPECT_LT(r.max_overlap, 0.02);  // of the minor semi-axis
  // Every grain ends inside the cavity.
  const auto& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_TRUE(e.wall().contains({p.x[i], p.y[i]}));
}

// Where the thesis's procedure could not settle: ψ = 87 %, α = 2.9.
TEST(Packing, SettlesLongGrainsAtHighSolidFraction) {
  Engine e(packing_params(200, 0.87, 2.9));
  const PackingResult r = e.pack(box(6e-3, 6e-3));
  EXPECT_TRUE(r.converged) << "residual " << r.residual_force << " after " << r.steps;
  EXPECT_NEAR(r.solid_fraction, 0.87, 1e-9);
  // Above random jamming some overlap must remain; bounded well below the run's limit.
  EXPECT_LT(r.max_overlap, 0.25) << "mean " << r.mean_overlap;
  RecordProperty("steps", std::to_string(r.steps));
  RecordProperty("max_overlap", std::to_string(r.max_overlap));
  RecordProperty("mean_overlap", std::to_string(r.mean_overlap));
  RecordProperty("wall_time_s", std::to_string(r.wall_time));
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

TEST(Packing, ThesisQuenchMethodAlsoRelaxesAtModerateFraction) {
  EngineParams p = packing_params(100, 0.65, 2.0);
  p.packing = PackingMethod::kRandomRelax;
  p.packing_max_steps = 400000;
  Engine e(p);
  const PackingResult r = e.pack(box(4e-3, 4e-3));
  EXPECT_LT(r.max_overlap, 0.05);
  EXPECT_TRUE(r.converged) << "residual " << r.residual_force;
}

TEST(Packing, RejectsACavityTooSmallForTheGrains) {
  EngineParams p = packing_params(10, 0.5, 2.0);
  Engine e(p);
  // A sliver 100 times wider than high: the minor semi-axis does not fit inside its height.
  EXPECT_THROW(e.pack(box(1e-2, 2e-5)), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::dem
