// The rotation update (rigid_body.h) on a torque-free prolate spheroid: kinetic energy and
// angular momentum over many periods, the quaternion's norm, and the precession of the
// symmetry axis about L at the analytic rate |L| / I⊥; then the same through the engine.
#include "dem_service/engine3d/rigid_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_service/engine3d/engine3d_impl.h"
#include "fixture3d.h"

namespace mushy::dem3d {
namespace {

constexpr double kAlpha = 1.67;  // the thesis's aspect ratio

struct FreeRotor {
  double max_energy_error = 0.0, max_momentum_error = 0.0, max_norm_error = 0.0;
  double max_cone_error = 0.0;
  double swept = 0.0;  // angle swept by the axis about L (rad)
  double expected = 0.0;
};

// Spins a spheroid of α = 1.67 with ω not along a principal axis for `periods` precession
// periods at `steps_per_period`, recording the invariants.
FreeRotor spin(double periods, int steps_per_period) {
  const Vec3 inertia = spheroid_inertia(1.0, kAlpha, 1.0);
  Quaternion q = Quaternion::from_axis_angle(normalized(Vec3{1, 2, 0.5}), 0.7);
  Vec3 w = Vec3{3.0, -1.0, 8.0};
  const double e0 = rotational_energy(q, w, inertia);
  const Vec3 l0 = angular_momentum(q, w, inertia);
  const Vec3 lhat = normalized(l0);
  const double rate = norm(l0) / inertia.x;  // precession about L of a symmetric top
  const double dt = 2.0 * std::numbers::pi / rate / steps_per_period;
  const auto steps = static_cast<long>(periods * steps_per_period);
  // A frame normal to L for the azimuth of the axis.
  const Vec3 u = normalized(cross(lhat, Vec3{1, 0, 0})), v = cross(lhat, u);
  const double cone0 = dot(body_z(q), lhat);
  FreeRotor r;
  double last = std::atan2(dot(body_z(q), v), dot(body_z(q), u));
  for (long s = 0; s < steps; ++s) {
    rotate_rigid_body(q, w, {}, inertia, dt);
    r.max_energy_error =
        std::max(r.max_energy_error, std::abs(rotational_energy(q, w, inertia) / e0 - 1.0));
    r.max_momentum_error =
        std::max(r.max_momentum_error, norm(angular_momentum(q, w, inertia) - l0) / norm(l0));
    r.max_norm_error = std::max(r.max_norm_error, std::abs(norm2(q) - 1.0));
    r.max_cone_error = std::max(r.max_cone_error, std::abs(dot(body_z(q), lhat) - cone0));
    const double now = std::atan2(dot(body_z(q), v), dot(body_z(q), u));
    double d = now - last;
    if (d > std::numbers::pi) d -= 2 * std::numbers::pi;
    if (d < -std::numbers::pi) d += 2 * std::numbers::pi;
    r.swept += d;
    last = now;
  }
  r.expected = rate * dt * static_cast<double>(steps);
  return r;
}

TEST(RigidBody, TorqueFreeSpheroidConservesEnergyAndAngularMomentumAndPrecessesAtTheAnalyticRate) {
  const FreeRotor r = spin(200.0, 200);
  const double rate_error = r.swept / r.expected - 1.0;
  std::printf(
      "[ measured ] free spheroid, 200 precession periods x 200 steps: max |dE/E| %.2e, "
      "max |dL|/|L| %.2e, max | |q|^2 - 1 | %.2e, cone drift %.2e, precession rate error %.2e\n",
      r.max_energy_error, r.max_momentum_error, r.max_norm_error, r.max_cone_error, rate_error);
  // The splitting keeps |L| and |q| to round-off and the energy error bounded (no drift).
  EXPECT_LT(r.max_momentum_error, 1e-11);
  EXPECT_LT(r.max_norm_error, 1e-13);
  EXPECT_LT(r.max_energy_error, 2e-3);
  EXPECT_LT(r.max_cone_error, 2e-3);
  EXPECT_NEAR(rate_error, 0.0, 1e-3);
}

TEST(RigidBody, TheSchemeIsSecondOrder) {
  // Halving the step quarters the energy error.
  const double e1 = spin(20.0, 100).max_energy_error, e2 = spin(20.0, 200).max_energy_error;
  EXPECT_NEAR(e1 / e2, 4.0, 0.4);
  // And the energy does not drift: 10x more periods, the same bound.
  EXPECT_LT(spin(200.0, 100).max_energy_error, 1.2 * e1);
}

TEST(RigidBody, ASphereTurnsExactlyAboutItsAngularVelocity) {
  const Vec3 inertia = spheroid_inertia(2.0, 1.0, 1.0);
  Quaternion q;
  Vec3 w{0, 0, 3.0};
  for (int s = 0; s < 1000; ++s) rotate_rigid_body(q, w, {}, inertia, 1e-3);
  const Vec3 x = rotate(q, {1, 0, 0});
  EXPECT_NEAR(x.x, std::cos(3.0), 1e-12);
  EXPECT_NEAR(x.y, std::sin(3.0), 1e-12);
  // A torque kicks L = I ω.
  rotate_rigid_body(q, w, {0.4 * 2.0, 0, 0}, inertia, 0.5);
  EXPECT_NEAR(w.x, 0.5, 1e-12);
}

// A kernel with the spheroid's mass properties and the sphere's (bounding) contact geometry:
// enough to run the engine's integration of a free, anisotropic grain.
struct FreeSpheroidKernel : SphereKernel {
  static double volume(double a, double b) { return spheroid_volume(a, b); }
  static Vec3 inertia(double mass, double a, double b) { return spheroid_inertia(mass, a, b); }
};

TEST(RigidBody, TheEngineIntegratesAFreeSpheroidWithTheSameInvariants) {
  Engine3DParams p = testing::thesis_params();
  p.aspect_ratio = kAlpha;
  Engine3D<FreeSpheroidKernel> e(p);
  const double b = testing::kR;
  Particles3D g = testing::grains(
      {{{0, 0, 0}, {}, {}, b, Quaternion::from_axis_angle({1, 0, 0}, 0.4), kAlpha * b}});
  e.place(g);
  // ω chosen so one precession period takes 400 steps.
  const Vec3 inertia = e.particles().inertia(0);
  const Vec3 dir = normalized(Vec3{0.3, 0.0, 1.0});
  const Vec3 l_body_dir = hadamard(inertia, dir);
  const double scale =
      2.0 * std::numbers::pi / (400 * e.time_step()) * inertia.x / norm(l_body_dir);
  e.particles().set_omega(0, rotate(e.particles().orientation(0), dir * scale));
  const double e0 = e.measure().kinetic_energy;
  const Vec3 l0 = angular_momentum_3d(e.particles());
  e.run(400 * 50);
  const double de = e.measure().kinetic_energy / e0 - 1.0;
  const double dl = norm(angular_momentum_3d(e.particles()) - l0) / norm(l0);
  std::printf("[ measured ] engine, free spheroid, 50 periods: dE/E %.2e, |dL|/|L| %.2e\n", de, dl);
  EXPECT_LT(std::abs(de), 1e-3);
  EXPECT_LT(dl, 1e-11);
}

}  // namespace
}  // namespace mushy::dem3d
