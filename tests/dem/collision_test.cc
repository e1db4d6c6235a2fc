// Two-grain collisions: energy is conserved without damping and lost exactly as the dashpot
// says with it; the critical time step is the real stability bound of the stiffest mode.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::box;
using testing::grains;
using testing::kinetic;
using testing::thesis_params;

constexpr double r = 1.6e-4;  // minor semi-axis (m), the default case's grain size

// Run until the grains have separated again; returns the steps taken.
std::uint64_t collide(Engine& e, std::uint64_t max_steps, bool* separated = nullptr) {
  std::uint64_t n = 0;
  bool touched = false;
  while (n < max_steps) {
    e.run(1);
    ++n;
    const bool touching = e.measure().contacts > 0;
    touched |= touching;
    if (touched && !touching) break;
  }
  if (separated) *separated = touched && n < max_steps;
  return n;
}

TEST(Collision, EllipsesHeadOnWithoutDampingConserveEnergy) {
  EngineParams p = thesis_params();
  p.tangential_law = "frictionless";
  Engine e(p);
  // Along their major axes, 1 % of r apart, closing at 2 mm/s.
  e.place(grains({{{-2 * r - 0.005 * r, 5e-3}, 0.0, 2 * r, r, {1e-3, 0}},
                  {{2 * r + 0.005 * r, 5e-3}, 0.0, 2 * r, r, {-1e-3, 0}}}),
          box(1e-2, 1e-2));
  const double e0 = e.total_energy();
  bool separated = false;
  collide(e, 200000, &separated);
  ASSERT_TRUE(separated);
  // Symplectic Euler at 0.05 Δt_crit: energy is conserved to O((ωΔt)²) over the contact.
  EXPECT_NEAR(e.total_energy() / e0, 1.0, 2e-3);
  // Head-on and symmetric: the velocities are reversed.
  EXPECT_NEAR(e.particles().vx[0], -1e-3, 2e-6);
  EXPECT_NEAR(e.particles().vx[1], 1e-3, 2e-6);
}

TEST(Collision, OffCentreEllipsesWithoutDampingConserveEnergyAndMomentum) {
  EngineParams p = thesis_params();
  p.tangential_law = "frictionless";
  Engine e(p);
  e.place(grains({{{-2.2 * r, 5e-3}, 0.3, 2 * r, r, {1e-3, 0}},
                  {{2.2 * r, 5e-3 + 0.8 * r}, -0.7, 2 * r, r, {-1e-3, 0.2e-3}}}),
          box(1e-2, 1e-2));
  const double e0 = e.total_energy();
  const auto& q = e.particles();
  const double px0 = q.mass[0] * q.vx[0] + q.mass[1] * q.vx[1];
  const double py0 = q.mass[0] * q.vy[0] + q.mass[1] * q.vy[1];
  bool separated = false;
  collide(e, 400000, &separated);
  ASSERT_TRUE(separated);
  EXPECT_NEAR(e.total_energy() / e0, 1.0, 2e-3);
  // Rotation was excited (the contact is off-centre), and momentum is exact.
  EXPECT_GT(std::abs(q.omega[0]) + std::abs(q.omega[1]), 0.0);
  const double scale = std::abs(px0) + std::abs(py0) + q.mass[0] * 1e-3;
  EXPECT_NEAR(q.mass[0] * q.vx[0] + q.mass[1] * q.vx[1], px0, 1e-12 * scale);
  EXPECT_NEAR(q.mass[0] * q.vy[0] + q.mass[1] * q.vy[1], py0, 1e-12 * scale);
}

TEST(Collision, DampingRemovesWhatTheDashpotDissipates) {
  EngineParams p = thesis_params();
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.tangential_law = "frictionless";
  const double zeta = 0.2;
  p.laws.normal_damping_ratio = zeta;
  // The dissipated work is summed as power × Δt with the step's starting velocities: first
  // order in Δt (0.7 % of the energy at 0.05 Δt_crit), hence the small step here.
  p.safety = 0.005;
  Engine e(p);
  e.place(grains({{{-1.01 * r, 5e-3}, 0.0, r, r, {1e-3, 0}},
                  {{1.01 * r, 5e-3}, 0.0, r, r, {-1e-3, 0}}}),
          box(1e-2, 1e-2));
  const double e0 = e.total_energy();
  double dissipated = 0.0;
  std::uint64_t n = 0;
  bool touched = false;
  while (n++ < 200000) {
    dissipated += e.run(1).dissipated;
    const bool touching = e.measure().contacts > 0;
    touched |= touching;
    if (touched && !touching) break;
  }
  ASSERT_TRUE(touched);
  const double e1 = e.total_energy();
  // Energy balance: what was lost is what the dashpot's power integrates to.
  EXPECT_NEAR((e0 - e1) / e0, dissipated / e0, 2e-3);
  // And the restitution is the linear dashpot's, e = exp(−πζ/√(1−ζ²)), up to the effect of
  // the no-tension clamp at the end of the contact (which only raises e slightly).
  const double e_lin = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  const double e_sim = std::abs(e.particles().vx[1]) / 1e-3;
  EXPECT_GT(e_sim, e_lin - 0.01);
  EXPECT_LT(e_sim, e_lin + 0.06);
}

// The stiffest mode of two discs: a sticking tangential spring couples translation and
// rotation, inverse mass 1/m_i + 1/m_j + r²/I_i + r²/I_j = 6/m. critical_time_step() is built
// on exactly this (with K_t = K_n), so Δt_crit = 2/ω must match the measured frequency.
TEST(CriticalStep, MatchesTheMeasuredFrequencyOfTheStiffestMode) {
  EngineParams p = thesis_params();
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.laws.tangential_stiffness = p.laws.normal_stiffness;
  p.friction = 10.0;  // always sticking
  p.safety = 0.02;
  // Pressed together between frictionless side walls (every overlap 1 % r, forces balanced)
  // and given a spin: the tangential spring between them oscillates, nothing else moves.
  p.wall_friction = 0.0;
  const double d = 0.01 * r;
  Engine e(p);
  e.place(
      grains({{{-(r - d / 2), 5e-3}, 0.0, r, r, {}, 1.0}, {{r - d / 2, 5e-3}, 0.0, r, r, {}, 1.0}}),
      box(4 * r - 3 * d, 1e-2));
  const double m = e.particles().mass[0];
  const double k = 0.5 * p.laws.tangential_stiffness;
  const double omega = std::sqrt(6.0 * k / m);
  EXPECT_NEAR(e.critical_time_step(), 2.0 / omega, 1e-9 * 2.0 / omega);
  // Count sign changes of the spin over a few periods.
  int crossings = 0;
  double last = e.particles().omega[0];
  const double period = 2 * std::numbers::pi / omega;
  const auto steps = static_cast<std::uint64_t>(5 * period / e.time_step());
  for (std::uint64_t s = 0; s < steps; ++s) {
    e.run(1);
    const double w = e.particles().omega[0];
    if ((w > 0) != (last > 0)) ++crossings;
    last = w;
  }
  EXPECT_NEAR(crossings, 10, 1);  // 2 per period over 5 periods
}

TEST(CriticalStep, AStepAboveTheCriticalOneIsRejectedBeforeTheRun) {
  EngineParams p = thesis_params();
  Engine probe(p);
  probe.place(grains({{{0, 5e-3}, 0.0, 2 * r, r}}), box(1e-2, 1e-2));
  p.time_step = 1.05 * probe.critical_time_step();
  Engine e(p);
  try {
    e.place(grains({{{0, 5e-3}, 0.0, 2 * r, r}}), box(1e-2, 1e-2));
    FAIL() << "an unstable time step was accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("exceeds the critical time step"), std::string::npos)
        << err.what();
  }
  p.time_step = 0.95 * probe.critical_time_step();
  Engine ok(p);
  EXPECT_NO_THROW(ok.place(grains({{{0, 5e-3}, 0.0, 2 * r, r}}), box(1e-2, 1e-2)));
}

TEST(CriticalStep, MassScalingLengthensItBySquareRoot) {
  EngineParams p = thesis_params();
  p.mass_scaling = 1.0;
  Engine a(p);
  a.place(grains({{{0, 5e-3}, 0.0, 2 * r, r}}), box(1e-2, 1e-2));
  p.mass_scaling = 1e6;
  Engine b(p);
  b.place(grains({{{0, 5e-3}, 0.0, 2 * r, r}}), box(1e-2, 1e-2));
  EXPECT_NEAR(b.critical_time_step() / a.critical_time_step(), 1e3, 1e-9);
}

TEST(Overlap, ExcessiveOverlapStopsTheRunWithAMessage) {
  EngineParams p = thesis_params();
  p.max_overlap = 0.3;
  Engine e(p);
  // Two grains placed far into each other: the first step detects it.
  e.place(grains({{{-0.8 * r, 5e-3}, 0.0, 2 * r, r}, {{0.8 * r, 5e-3}, 0.0, 2 * r, r}}),
          box(1e-2, 1e-2));
  try {
    e.run(1);
    FAIL() << "an overlap beyond time.max_overlap went unnoticed";
  } catch (const NumericalError& err) {
    EXPECT_NE(std::string(err.what()).find("time.max_overlap"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace mushy::dem
