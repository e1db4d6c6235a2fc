// Two-sphere collisions: energy is conserved without damping, the rebound is the dashpot's
// restitution with it, momentum and angular momentum are exact; a sliding sphere ends up
// rolling at 5/7 of its speed (the tangential spring, its Coulomb cap and the contact moment);
// the critical time step is enforced and numerical failures name the grain and the step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_service/metrics/metrics3d.h"
#include "fixture3d.h"

namespace mushy::dem3d {
namespace {

using testing::grains;
using testing::kR;
using testing::thesis_params;
constexpr double r = kR;

// Run until the grains have touched and separated again.
bool collide(SphereEngine& e, std::uint64_t max_steps, double* dissipated = nullptr) {
  bool touched = false;
  for (std::uint64_t n = 0; n < max_steps; ++n) {
    const IncrementStats3D s = e.run(1);
    if (dissipated) *dissipated += s.dissipated;
    const bool touching = e.measure().contacts > 0;
    touched |= touching;
    if (touched && !touching) return true;
  }
  return false;
}

TEST(Collision3D, HeadOnWithoutDampingConservesEnergy) {
  Engine3DParams p = thesis_params();
  p.tangential_law = "frictionless";
  SphereEngine e(p);
  e.place(grains({{{-1.005 * r, 0, 0}, {1e-3, 0, 0}}, {{1.005 * r, 0, 0}, {-1e-3, 0, 0}}}));
  const double e0 = e.total_energy();
  ASSERT_TRUE(collide(e, 200000));
  const double drift = e.total_energy() / e0 - 1.0;
  std::printf("[ measured ] head-on, no damping: energy drift %.3e at %.3f dt_crit\n", drift,
              e.time_step() / e.critical_time_step());
  // Symplectic Euler: O((ωΔt)²) over the contact, nothing left after it.
  EXPECT_NEAR(drift, 0.0, 2e-3);
  EXPECT_NEAR(e.particles().vx[0], -1e-3, 2e-6);
  EXPECT_NEAR(e.particles().vx[1], 1e-3, 2e-6);
}

TEST(Collision3D, ObliqueFrictionalCollisionConservesMomentumAndAngularMomentum) {
  Engine3DParams p = thesis_params();
  p.friction = 0.5;
  p.laws.tangential_damping_ratio = 0.1;
  SphereEngine e(p);
  e.place(grains({{{-1.2 * r, 0.3 * r, -0.2 * r}, {1e-3, 0, 0}, {0, 0, 20}},
                  {{1.2 * r, -0.4 * r, 0.5 * r}, {-1e-3, 0.2e-3, 0}, {5, -10, 0}}}));
  const Vec3 p0 = linear_momentum_3d(e.particles()), l0 = angular_momentum_3d(e.particles());
  const double e0 = e.total_energy();
  ASSERT_TRUE(collide(e, 400000));
  const Vec3 p1 = linear_momentum_3d(e.particles()), l1 = angular_momentum_3d(e.particles());
  const double pscale = e.particles().mass[0] * 1e-3, lscale = norm(l0) + pscale * r;
  EXPECT_NEAR(norm(p1 - p0) / pscale, 0.0, 1e-12);
  EXPECT_NEAR(norm(l1 - l0) / lscale, 0.0, 1e-10);  // round-off over ~10⁵ steps
  // Friction acted: spins changed and energy was lost, but never gained.
  EXPECT_GT(norm(e.particles().omega(0) - Vec3{0, 0, 20}), 1.0);
  EXPECT_LT(e.total_energy(), e0);
}

TEST(Collision3D, DampedReboundMatchesTheDashpotRestitution) {
  Engine3DParams p = thesis_params();
  p.tangential_law = "frictionless";
  const double zeta = 0.2;
  p.laws.normal_damping_ratio = zeta;
  p.safety = 0.005;  // the dissipated work is summed first order in Δt
  SphereEngine e(p);
  e.place(grains({{{-1.005 * r, 0, 0}, {1e-3, 0, 0}}, {{1.005 * r, 0, 0}, {-1e-3, 0, 0}}}));
  const double e0 = e.total_energy();
  double dissipated = 0.0;
  ASSERT_TRUE(collide(e, 400000, &dissipated));
  // Energy balance: what was lost is what the dashpot's power integrates to.
  EXPECT_NEAR((e0 - e.total_energy()) / e0, dissipated / e0, 2e-3);
  // e = exp(−πζ/√(1−ζ²)) for the linear spring-dashpot; the no-tension clamp at the end of the
  // contact only raises it slightly.
  const double e_lin = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  const double e_sim = e.particles().vx[1] / 1e-3;
  std::printf("[ measured ] restitution %.4f, linear dashpot predicts %.4f\n", e_sim, e_lin);
  EXPECT_GT(e_sim, e_lin - 0.01);
  EXPECT_LT(e_sim, e_lin + 0.06);
}

// A sphere launched sliding on a frictional plane: friction μ m g decelerates it and spins it
// up until v = ω r, at v = 5/7 v0 (I = 2/5 m r²), then it rolls on.
TEST(Collision3D, SlidingSphereEndsRollingAtFiveSevenths) {
  Engine3DParams p = thesis_params();
  p.mass_scaling = 1.0;
  p.laws = {1e3, 1e3, 0.5, 0.5};  // soft, so the gravity overlap is resolved
  p.wall_friction = 0.3;
  p.gravity = {0, 0, -9.81};
  p.safety = 0.1;
  p.neighbour_skin = 0.002;  // rebuild the lists often: the history must survive
  SphereEngine e(p);
  e.set_dies(0.0, 1.0);
  const double k = 1e3;
  const double m = 7860.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double v0 = 0.01;
  e.place(grains({{{0, 0, r - m * 9.81 / k}, {v0, 0, 0}}}));
  const double t_slide = 2.0 * v0 / (7.0 * 0.3 * 9.81);
  e.run(static_cast<std::uint64_t>(3.0 * t_slide / e.time_step()));
  const auto& q = e.particles();
  std::printf("[ measured ] rolling: v/v0 = %.5f (5/7 = %.5f), omega r / v = %.5f, %llu builds\n",
              q.vx[0] / v0, 5.0 / 7.0, q.wy[0] * r / q.vx[0],
              static_cast<unsigned long long>(e.neighbours().builds()));
  EXPECT_NEAR(q.vx[0] / v0, 5.0 / 7.0, 3e-3);
  EXPECT_NEAR(q.wy[0] * r / q.vx[0], 1.0, 3e-3);  // rolling along +x turns about +y
  EXPECT_GT(e.neighbours().builds(), 5u);
}

TEST(CriticalStep3D, AStepAboveTheCriticalOneIsRejected) {
  Engine3DParams p = thesis_params();
  SphereEngine probe(p);
  probe.place(grains({{{0, 0, 0}}}));
  // ω² = 2 k (1/m + r²/I) = 2 k · 3.5 / m for a sphere.
  const double m = probe.particles().mass[0];
  EXPECT_NEAR(probe.critical_time_step(), 2.0 / std::sqrt(2.0 * 6.5e10 * 3.5 / m),
              1e-12 * probe.critical_time_step());
  p.time_step = 1.05 * probe.critical_time_step();
  SphereEngine e(p);
  try {
    e.place(grains({{{0, 0, 0}}}));
    FAIL() << "an unstable time step was accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("exceeds the critical time step"), std::string::npos)
        << err.what();
  }
  p.time_step = 0.95 * probe.critical_time_step();
  SphereEngine ok(p);
  EXPECT_NO_THROW(ok.place(grains({{{0, 0, 0}}})));
}

TEST(Failure3D, ANonFiniteStateNamesTheGrainAndTheStep) {
  SphereEngine e(thesis_params());
  e.place(grains({{{0, 0, 0}}, {{10 * r, 0, 0}}}));
  e.run(3);
  e.particles().vy[1] = std::nan("");
  try {
    e.run(1);
    FAIL() << "a NaN went unnoticed";
  } catch (const NumericalError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("grain 1"), std::string::npos) << m;
    EXPECT_NE(m.find("step 4"), std::string::npos) << m;
  }
}

TEST(Failure3D, ExcessiveOverlapStopsTheRun) {
  Engine3DParams p = thesis_params();
  p.max_overlap = 0.3;
  SphereEngine e(p);
  e.place(grains({{{-0.8 * r, 0, 0}}, {{0.8 * r, 0, 0}}}));
  try {
    e.run(1);
    FAIL() << "an overlap beyond time.max_overlap went unnoticed";
  } catch (const NumericalError& err) {
    EXPECT_NE(std::string(err.what()).find("time.max_overlap"), std::string::npos) << err.what();
  }
}

TEST(Laws3D, UnknownNamesAndBadCoefficientsAreRefusedByName) {
  Engine3DParams p = thesis_params();
  p.normal_law = "hertz";
  try {
    SphereEngine e(p);
    FAIL();
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("linear-spring"), std::string::npos) << err.what();
  }
  p = thesis_params();
  p.laws.normal_damping_ratio = 1.5;
  EXPECT_THROW(SphereEngine{p}, std::invalid_argument);
  p = thesis_params();
  p.mass_scaling = 0.5;
  try {
    SphereEngine e(p);
    FAIL();
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("time.mass_scaling"), std::string::npos);
  }
}

}  // namespace
}  // namespace mushy::dem3d
