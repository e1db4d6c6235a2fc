// The spheroid engine (Engine3D<SpheroidKernel>): the kernel against closed forms, two-grain
// collisions (energy kept without damping, the dashpot's loss with it, momenta exact), a grain
// settling on a die, packings at the thesis's chapter-4 conditions (α = 1.67, ψ = 30 % and
// 40 %, 293 grains, H = D) by both dispositions with A at 0 %, and an axisymmetric upsetting
// inside a revolved cylindrical profile in which the grains turn toward the plane of the dies.
// Both pair methods (common normal [4.9–4.15], Perram–Wertheim) run every dynamic test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_service/engine3d/engine3d_impl.h"  // instantiates the centre-line-only engine
#include "dem_service/engine3d/hcp_lattice.h"
#include "dem_service/metrics/metrics3d.h"
#include "fixture3d.h"

namespace mushy::dem3d {
namespace {

using testing::grains;
using testing::kR;
using testing::thesis_params;
constexpr double r = kR;
constexpr double kAlpha = 1.67;
constexpr double a = kAlpha * r;

const char* method_name(PairMethod3D m) {
  return m == PairMethod3D::kCommonNormal ? "common normal" : "Perram-Wertheim";
}

Engine3DParams spheroid_params(PairMethod3D m) {
  Engine3DParams p = thesis_params();
  p.aspect_ratio = kAlpha;
  p.pair_method = m;
  return p;
}

// Axis along x (the body z axis turned onto x).
const Quaternion kAlongX = Quaternion::from_axis_angle({0, 1, 0}, std::numbers::pi / 2);

TEST(SpheroidKernel3D, PairPlaneAndDragAgainstClosedForms) {
  for (const PairMethod3D m : {PairMethod3D::kCommonNormal, PairMethod3D::kPerramWertheim}) {
    const SpheroidKernel k(spheroid_params(m));
    GeometryCounters3D count;
    double warm = std::nan("");
    // Coaxial along x: δ = a_i + a_j − d.
    Particles3D p =
        grains({{{0, 0, 0}, {}, {}, r, kAlongX, a}, {{1.9 * a, 0, 0}, {}, {}, r, kAlongX, a}});
    Contact3D c = k.pair(p, 0, 1, &warm, count);
    ASSERT_TRUE(c.touching) << method_name(m);
    EXPECT_NEAR(c.overlap, 0.1 * a, 1e-9 * a) << method_name(m);
    EXPECT_NEAR(c.normal.x, 1.0, 1e-9);
    EXPECT_TRUE(std::isfinite(warm)) << "the warm start is kept in the history";
    // Side by side (both axes along z, centres along x): δ = 2b − d.
    p = grains({{{0, 0, 0}, {}, {}, r, {}, a}, {{1.95 * r, 0, 0}, {}, {}, r, {}, a}});
    warm = std::nan("");
    c = k.pair(p, 0, 1, &warm, count);
    EXPECT_NEAR(c.overlap, 0.05 * r, 1e-9 * r) << method_name(m);
    // Apart beyond the bounding test: not touching, no failure.
    p = grains({{{0, 0, 0}, {}, {}, r, {}, a}, {{2.5 * r, 0, 0}, {}, {}, r, {}, a}});
    c = k.pair(p, 0, 1, &warm, count);
    EXPECT_FALSE(c.touching);
    EXPECT_EQ(count.evaluations, 3u);
    EXPECT_EQ(count.failures, 0u);
  }
  // Plane z = 0, grain side up: standing on its tip δ = a − z, lying δ = b − z [4.2–4.8].
  Particles3D p =
      grains({{{0, 0, 0.99 * a}, {}, {}, r, {}, a}, {{0, 0, 0.99 * r}, {}, {}, r, kAlongX, a}});
  EXPECT_NEAR(SpheroidKernel::plane(p, 0, {0, 0, 0}, {0, 0, 1}).overlap, 0.01 * a, 1e-12 * a);
  EXPECT_NEAR(SpheroidKernel::plane(p, 1, {0, 0, 0}, {0, 0, 1}).overlap, 0.01 * r, 1e-12 * r);
  // ℓ of the drag [4.24]: 2a moving across the axis, 2b along it.
  EXPECT_NEAR(SpheroidKernel::width_across(p, 0, {1, 0, 0}), 2 * a, 1e-12 * a);
  EXPECT_NEAR(SpheroidKernel::width_across(p, 0, {0, 0, 1}), 2 * r, 1e-12 * r);
  // Mass properties: V = 4/3 π a b², I_axis = 2/5 m b², I_perp = 1/5 m (a² + b²).
  EXPECT_NEAR(SpheroidKernel::volume(a, r), 4.0 / 3.0 * std::numbers::pi * a * r * r, 1e-24);
  const Vec3 i = SpheroidKernel::inertia(2.0, a, r);
  EXPECT_NEAR(i.z, 0.8 * r * r, 1e-20);
  EXPECT_NEAR(i.x, 0.4 * (a * a + r * r), 1e-20);
}

// Run until the grains have touched and separated again.
bool collide(SpheroidEngine& e, std::uint64_t max_steps, double* dissipated = nullptr) {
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

// An oblique hit of two randomly turned spheroids, 1 % of r apart along x at the start, offset
// across it: the contact point is off both centres, so the collision sets them spinning.
Particles3D oblique_pair() {
  Random rng(5);
  Particles3D p =
      grains({{{0, 0.35 * r, -0.1 * r}, {1e-3, 0, 0}, {}, r, random_orientation(rng), a},
              {{0, -0.3 * r, 0.2 * r}, {-1e-3, 0, 0}, {}, r, random_orientation(rng), a}});
  const Vec3 x{1, 0, 0};
  p.x[0] = -(0.5 * dem::width_along(SpheroidKernel::spheroid(p, 0), x) + 0.005 * r);
  p.x[1] = 0.5 * dem::width_along(SpheroidKernel::spheroid(p, 1), x) + 0.005 * r;
  return p;
}

class SpheroidMethods : public ::testing::TestWithParam<PairMethod3D> {};

TEST_P(SpheroidMethods, ObliqueCollisionWithoutDampingConservesEnergyAndMomenta) {
  Engine3DParams p = spheroid_params(GetParam());
  p.tangential_law = "frictionless";
  p.safety = 0.02;
  SpheroidEngine e(p);
  e.place(oblique_pair());
  const double e0 = e.total_energy();
  const Vec3 p0 = linear_momentum_3d(e.particles()), l0 = angular_momentum_3d(e.particles());
  ASSERT_TRUE(collide(e, 400000));
  const Particles3D& q = e.particles();
  const double drift = e.total_energy() / e0 - 1.0;
  const double spin = rotational_energy(q.orientation(0), q.omega(0), q.inertia(0)) +
                      rotational_energy(q.orientation(1), q.omega(1), q.inertia(1));
  const Measures3D m = e.measure();
  std::printf(
      "[ measured ] spheroids, oblique, no damping, %s: energy drift %.3e, rotational share "
      "%.3f, %llu evaluations, %llu failures\n",
      method_name(GetParam()), drift, spin / e0,
      static_cast<unsigned long long>(m.geometry.evaluations),
      static_cast<unsigned long long>(m.geometry.failures));
  EXPECT_GT(spin / e0, 0.01);  // the hit was oblique: energy went into rotation and back
  EXPECT_NEAR(drift, 0.0, 2e-3);
  const double pscale = q.mass[0] * 1e-3;
  EXPECT_NEAR(norm(linear_momentum_3d(q) - p0) / pscale, 0.0, 1e-12);
  EXPECT_NEAR(norm(angular_momentum_3d(q) - l0) / (norm(l0) + pscale * r), 0.0, 1e-10);
  EXPECT_GT(m.geometry.evaluations, 10u);
  EXPECT_EQ(m.geometry.failures + m.geometry.fallback_failures, 0u);
}

// Coaxial head-on hit: δ = 2a − d along the axis, a one-dimensional spring-dashpot whose
// restitution is exp(−πζ/√(1−ζ²)); and the energy lost is the dashpot's work.
TEST_P(SpheroidMethods, DampedCoaxialReboundMatchesTheDashpotRestitution) {
  Engine3DParams p = spheroid_params(GetParam());
  p.tangential_law = "frictionless";
  const double zeta = 0.2;
  p.laws.normal_damping_ratio = zeta;
  p.safety = 0.005;
  SpheroidEngine e(p);
  e.place(grains({{{-1.005 * a, 0, 0}, {1e-3, 0, 0}, {}, r, kAlongX, a},
                  {{1.005 * a, 0, 0}, {-1e-3, 0, 0}, {}, r, kAlongX, a}}));
  const double e0 = e.total_energy();
  double dissipated = 0.0;
  ASSERT_TRUE(collide(e, 400000, &dissipated));
  EXPECT_NEAR((e0 - e.total_energy()) / e0, dissipated / e0, 2e-3);
  const double e_lin = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  const double e_sim = e.particles().vx[1] / 1e-3;
  std::printf("[ measured ] coaxial spheroids, %s: restitution %.4f, linear dashpot %.4f\n",
              method_name(GetParam()), e_sim, e_lin);
  EXPECT_GT(e_sim, e_lin - 0.01);
  EXPECT_LT(e_sim, e_lin + 0.06);
  EXPECT_NEAR(e.particles().vy[1], 0.0, 1e-12);  // the axis stays the line of centres
}

// Oblique, with normal and tangential damping and friction (the pair may stay in rolling
// contact, so a fixed span is run): every joule lost is accounted for by the dashpots' and the
// sliding's power, summed step by step (first order in Δt).
TEST_P(SpheroidMethods, DampedObliqueCollisionLosesWhatTheDampingAndFrictionDissipate) {
  Engine3DParams p = spheroid_params(GetParam());
  p.laws.normal_damping_ratio = 0.3;
  p.laws.tangential_damping_ratio = 0.3;
  p.friction = 0.3;
  p.safety = 0.02;
  SpheroidEngine e(p);
  e.place(oblique_pair());
  const double e0 = e.total_energy();
  double dissipated = 0.0;
  bool touched = false;
  for (int k = 0; k < 6000; ++k) {
    dissipated += e.run(100).dissipated;
    touched |= e.measure().contacts > 0;
  }
  ASSERT_TRUE(touched);
  const double lost = (e0 - e.total_energy()) / e0;
  std::printf("[ measured ] oblique damped spheroids, %s: lost %.4f of E0, dissipation %.4f\n",
              method_name(GetParam()), lost, dissipated / e0);
  EXPECT_GT(lost, 0.05);
  EXPECT_NEAR(lost, dissipated / e0, 3e-3);
}

INSTANTIATE_TEST_SUITE_P(BothMethods, SpheroidMethods,
                         ::testing::Values(PairMethod3D::kCommonNormal,
                                           PairMethod3D::kPerramWertheim),
                         [](const auto& info) {
                           return std::string(info.param == PairMethod3D::kCommonNormal
                                                  ? "CommonNormal"
                                                  : "PerramWertheim");
                         });

Engine3DParams die_params() {
  Engine3DParams p = spheroid_params(PairMethod3D::kPerramWertheim);
  p.mass_scaling = 1.0;
  p.laws = {1e3, 1e3, 0.5, 0.5};  // soft, so the gravity overlap is resolved
  p.wall_friction = 0.3;
  p.gravity = {0, 0, -9.81};
  p.safety = 0.2;
  return p;
}

// Dropped from 1 % of r onto a die, lying on its side and standing on its tip: each comes to
// rest at the spring's static overlap k δ = m g, centre at b − δ and a − δ (the plane contact's
// δ [4.2–4.8] with the semi-axis facing the die).
TEST(SpheroidWalls3D, LyingAndStandingSpheroidsSettleToTheStaticOverlap) {
  SpheroidEngine e(die_params());
  e.set_dies(0.0, 1.0);
  e.place(grains(
      {{{0, 0, 1.01 * r}, {}, {}, r, kAlongX, a}, {{5 * a, 0, 1.01 * a}, {}, {}, r, {}, a}}));
  e.run(40000);
  const double m = e.particles().mass[0];
  const double delta = m * 9.81 / 1e3;
  const double lying = r - e.particles().z[0], standing = a - e.particles().z[1];
  std::printf("[ measured ] spheroids on a die: overlap / (m g / k) lying %.8f, standing %.8f\n",
              lying / delta, standing / delta);
  EXPECT_NEAR(lying / delta, 1.0, 1e-6);
  EXPECT_NEAR(standing / delta, 1.0, 1e-6);
  EXPECT_NEAR(e.measure().die_force[0], 2 * m * 9.81, 1e-6 * m * 9.81);
  EXPECT_NEAR(sin_phi(e.particles().axis(0)), 1.0, 1e-9);  // nothing turned them
  EXPECT_NEAR(sin_phi(e.particles().axis(1)), 0.0, 1e-9);
}

// Released tilted at 60° from the vertical, it falls over onto its side (|sin φ| near 1; it
// then rocks, as a rolling spheroid does, with little to damp it), and the energy it lost is what
// the dashpots and sliding dissipated.
TEST(SpheroidWalls3D, ATiltedSpheroidFallsOverAndAccountsForItsEnergy) {
  SpheroidEngine e(die_params());
  e.set_dies(0.0, 1.0);
  const Quaternion q = Quaternion::from_axis_angle({0, 1, 0}, std::numbers::pi / 3);
  const double h = std::sqrt(a * a * 0.25 + r * r * 0.75);  // support height at 60°
  e.place(grains({{{0, 0, h}, {}, {}, r, q, a}}));
  const double e0 = e.total_energy();
  const double fall = e.particles().mass[0] * 9.81 * (h - r);  // the potential energy to lose
  double most = 0.0, dissipated = 0.0;
  for (int k = 0; k < 200; ++k) {
    dissipated += e.run(500).dissipated;
    most = std::max(most, sin_phi(e.particles().axis(0)));
  }
  const double balance = (e0 - e.total_energy() - dissipated) / fall;
  std::printf(
      "[ measured ] tilted spheroid: largest |sin phi| %.4f, energy balance %.2e of the "
      "fall, dissipated %.3f of it\n",
      most, balance, dissipated / fall);
  EXPECT_GT(most, 0.97);
  EXPECT_NEAR(balance, 0.0, 1e-2);
  EXPECT_EQ(e.measure().geometry.wall_failures, 0u);
}

// ------------------------------------------------------------------ packing, chapter 4

Engine3DParams packing_params(double fraction, PackingMethod3D method) {
  Engine3DParams p = spheroid_params(PairMethod3D::kPerramWertheim);
  p.count = 293;
  p.solid_fraction = fraction;
  p.safety = 0.5;
  p.packing = method;
  p.packing_max_steps = 100000;
  return p;
}

struct PackCase {
  double fraction;
  PackingMethod3D method;
};

class SpheroidPacking : public ::testing::TestWithParam<PackCase> {};

// Thesis chapter 4: 293 spheroids, α = 1.67, in a cylinder of height = diameter.
TEST_P(SpheroidPacking, ReachesTheTargetWithBoundedOverlapAndReportsA) {
  const PackCase pc = GetParam();
  const double radius = 1.5e-3, height = 2 * radius;
  SpheroidEngine e(packing_params(pc.fraction, pc.method));
  const PackingResult3D res = e.pack_cylinder(radius, height);
  const bool hcp = pc.method == PackingMethod3D::kHcpQuench;
  const double sigma = std::sqrt(2.0 / 3.0 - std::numbers::pi * std::numbers::pi / 16.0);
  const double tol = 4.0 * sigma / std::sqrt(293.0);
  std::printf(
      "[ measured ] %s, 293 spheroids a = 1.67 at %.2f: A(0 %%) = %.4f (pi/4 = %.4f, 4 sigma "
      "%.3f), %llu steps, initial overlap %.3f r, max overlap %.2e r, mean %.2e r, residual "
      "%.1e, %llu pair failures, %.2f s\n",
      hcp ? "HCP quench" : "grow-relax", pc.fraction, res.alignment, std::numbers::pi / 4, tol,
      static_cast<unsigned long long>(res.steps), res.initial_max_overlap, res.max_overlap,
      res.mean_overlap, res.residual_force, static_cast<unsigned long long>(res.geometry.failures),
      res.wall_time);
  EXPECT_TRUE(res.converged) << "residual " << res.residual_force;
  EXPECT_NEAR(res.solid_fraction, pc.fraction, 1e-9);
  EXPECT_LT(res.max_overlap, 0.02);
  const Particles3D& p = e.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    // Inside the walls to the residual overlap: the deepest point of every grain.
    const Vec3 radial = normalized(Vec3{p.x[i], p.y[i], 0.0});
    const double reach_r = 0.5 * dem::width_along(SpheroidKernel::spheroid(p, i), radial);
    const double reach_z = 0.5 * dem::width_along(SpheroidKernel::spheroid(p, i), {0, 0, 1});
    EXPECT_LT(std::hypot(p.x[i], p.y[i]) + reach_r, radius + 0.02 * res.minor_semi_axis);
    EXPECT_GT(p.z[i] - reach_z, -0.02 * res.minor_semi_axis);
    EXPECT_LT(p.z[i] + reach_z, height + 0.02 * res.minor_semi_axis);
  }
  EXPECT_EQ(res.geometry.fallback_failures, 0u);
  // Random orientation: the grown packing keeps it (A = π/4 within 4σ); the lattice's quench
  // is only reported (the thesis found its packings partly aligned), within a loose band.
  if (!hcp)
    EXPECT_NEAR(res.alignment, std::numbers::pi / 4, tol);
  else
    EXPECT_NEAR(res.alignment, std::numbers::pi / 4, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Chapter4, SpheroidPacking,
                         ::testing::Values(PackCase{0.3, PackingMethod3D::kHcpQuench},
                                           PackCase{0.4, PackingMethod3D::kHcpQuench},
                                           PackCase{0.3, PackingMethod3D::kGrowRelax},
                                           PackCase{0.4, PackingMethod3D::kGrowRelax}),
                         [](const auto& info) {
                           return std::string(info.param.method == PackingMethod3D::kHcpQuench
                                                  ? "Hcp"
                                                  : "GrowRelax") +
                                  (info.param.fraction < 0.35 ? "30" : "40");
                         });

}  // namespace
}  // namespace mushy::dem3d

namespace mushy::dem3d {
namespace {

// Axisymmetric upsetting (chapter 4's scene without the FEM): the packed magnet of 293 grains
// at 40 % between two dies, inside a revolved cylindrical profile; the upper die comes down by
// 25 % while the profile's radius grows as 1/√(1 − 0.25), so the cavity keeps its volume (as the
// capsule's interface would). The grains are squeezed out radially and turn toward the plane of
// the dies: A rises from its random value. Asserted: A(25 %) > A(0 %) + 0.02, the solid fraction
// is unchanged, every grain stays inside, the overlaps stay bounded (the engine stops past
// time.max_overlap) and no pair method failed.
TEST_P(SpheroidMethods, UpsettingInsideARevolvedProfileAlignsTheGrains) {
  const double radius = 1.5e-3, height = 2 * radius;
  Engine3DParams p = packing_params(0.4, PackingMethod3D::kGrowRelax);
  p.pair_method = GetParam();
  p.laws.normal_damping_ratio = 0.3;
  p.laws.tangential_damping_ratio = 0.3;
  SpheroidEngine e(p);
  const PackingResult3D packed = e.pack_cylinder(radius, height);
  const double a0 = e.measure().alignment;
  const double reduction = 0.25, grown = radius / std::sqrt(1 - reduction);
  const std::vector<Vec2> target{{grown, 0.0}, {grown, height}};
  const double duration = 600 * e.time_step();
  IncrementStats3D s = e.advance({{0.0, (1 - reduction) * height}}, &target, duration);
  const Measures3D m = e.measure();
  std::printf(
      "[ measured ] upsetting 25 %% in a revolved profile, %s: A %.4f -> %.4f over %llu steps, "
      "solid fraction %.3f -> %.3f, max overlap %.3f r, %llu pair evaluations, %llu failures, "
      "%llu wall failures\n",
      method_name(GetParam()), a0, m.alignment, static_cast<unsigned long long>(s.steps),
      packed.solid_fraction, m.solid_fraction, s.max_overlap,
      static_cast<unsigned long long>(s.geometry.evaluations),
      static_cast<unsigned long long>(s.geometry.failures + s.geometry.fallback_failures),
      static_cast<unsigned long long>(s.geometry.wall_failures));
  EXPECT_GT(m.alignment, a0 + 0.02);
  EXPECT_NEAR(m.solid_fraction, packed.solid_fraction, 1e-9);
  EXPECT_LT(s.max_overlap, 0.3);
  EXPECT_EQ(s.geometry.failures + s.geometry.fallback_failures, 0u);
  const Particles3D& q = e.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_LT(std::hypot(q.x[i], q.y[i]), grown) << "grain " << i;
    EXPECT_GT(q.z[i], 0.0);
    EXPECT_LT(q.z[i], (1 - reduction) * height);
  }
}

}  // namespace

// The spheroid engine without the capsule pre-test (the original centre-line test only).
template class Engine3D<SpheroidKernelCentreLine>;

namespace {

// The capsule pre-test changes no contact: ~150 grains on a lattice of spacing 2a (apart
// whatever their orientation) thrown at each other at up to 2 m/s inside a cylinder while the
// upper die comes down by 5 %, once with SpheroidKernel and once with the centre-line test only.
// Asserted: the same pairs touch at the end, the same contact counts, and positions and
// velocities agree to 1e-4 b and 1e-4 m/s: not bitwise, since the engines differ in the warm
// starts (a pair proved apart starts cold), so by the pair methods' convergence tolerance
// amplified over 1500 steps of collisions (measured: 7e-7 b with Perram–Wertheim; 8e-6 b with
// the common normal, whose fallback to Perram–Wertheim may trigger differently).
TEST_P(SpheroidMethods, CapsulePretestLeavesTheDynamicsUnchanged) {
  Engine3DParams p = spheroid_params(GetParam());
  p.safety = 0.3;
  p.laws.normal_damping_ratio = 0.3;
  p.laws.tangential_damping_ratio = 0.3;
  const double radius = 6 * a, height = 12 * a;
  std::vector<Vec3> sites = hcp_sites(2 * a, radius - a, a, height - a);
  Particles3D g;
  g.resize(sites.size());
  Random rng(21);
  for (std::size_t i = 0; i < sites.size(); ++i) {
    g.set_position(i, sites[i]);
    g.set_orientation(i, random_orientation(rng));
    g.set_velocity(i, {rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)});
    g.a[i] = a;
    g.b[i] = r;
  }
  SpheroidEngine with(p);
  Engine3D<SpheroidKernelCentreLine> without(p);
  auto setup = [&](auto& e) {
    e.set_dies(0.0, height);
    e.set_profile({{radius, 0.0}, {radius, height}});
    e.place(g);
  };
  setup(with);
  setup(without);
  const double duration = 1500 * with.time_step();
  const IncrementStats3D s1 = with.advance_dies(0.0, 0.95 * height, duration);
  const IncrementStats3D s2 = without.advance_dies(0.0, 0.95 * height, duration);
  const Measures3D m1 = with.measure(), m2 = without.measure();
  double dx = 0.0, dv = 0.0;
  const Particles3D &q1 = with.particles(), &q2 = without.particles();
  for (std::size_t i = 0; i < q1.size(); ++i) {
    dx = std::max(dx, norm(q1.position(i) - q2.position(i)));
    dv = std::max(dv, norm(q1.velocity(i) - q2.velocity(i)));
  }
  const auto& l1 = with.neighbours().pairs();
  const auto& l2 = without.neighbours().pairs();
  ASSERT_EQ(l1.size(), l2.size());
  std::size_t differ = 0, touching = 0;
  for (std::size_t k = 0; k < l1.size(); ++k) {
    differ += l1[k].touching != l2[k].touching;
    touching += l1[k].touching;
  }
  std::printf(
      "[ measured ] capsule pre-test on/off, %s, %zu grains, %llu steps: max |dx| %.3g b, "
      "max |dv| %.3g m/s, %u/%u contacts, %zu touching pairs, %zu differing\n",
      method_name(GetParam()), q1.size(), static_cast<unsigned long long>(s1.steps), dx / r, dv,
      m1.contacts, m2.contacts, touching, differ);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(m1.contacts, m2.contacts);
  EXPECT_EQ(m1.wall_contacts, m2.wall_contacts);
  EXPECT_EQ(s1.geometry.evaluations, s2.geometry.evaluations);
  EXPECT_LT(dx, 1e-4 * r);
  EXPECT_LT(dv, 1e-4);
  EXPECT_GT(touching, 5u);  // the scene does make contacts
  EXPECT_GT(s1.geometry.evaluations, 10000u);
}

}  // namespace
}  // namespace mushy::dem3d
