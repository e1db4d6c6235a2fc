// Walls: a grain settles on a die to the spring's static overlap; the sphere-frustum and ring
// contacts against closed forms and a brute-force sampling of the surface; a sphere bouncing
// inside a revolved profile (fixed, then shrinking) stays inside and, frictionless, keeps its
// energy; the profile's volume and motion.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem_service/engine3d/sphere_kernel.h"
#include "dem_service/walls/revolved_profile.h"
#include "fixture3d.h"
#include "support/random.h"

namespace mushy::dem3d {
namespace {

using testing::grains;
using testing::kR;
using testing::thesis_params;
constexpr double r = kR;

TEST(Walls3D, AGrainOnADieSettlesToTheStaticOverlap) {
  Engine3DParams p = thesis_params();
  p.mass_scaling = 1.0;
  p.laws = {1e3, 1e3, 0.3, 0.3};
  p.gravity = {0, 0, -9.81};
  p.safety = 0.1;
  SphereEngine e(p);
  e.set_dies(0.0, 1.0);
  e.place(grains({{{0, 0, 1.01 * r}}}));  // dropped from 1 % of r above the die
  e.run(20000);
  const double m = e.particles().mass[0];
  const double delta = m * 9.81 / 1e3;  // k δ = m g
  const double got = r - e.particles().z[0];
  std::printf("[ measured ] static overlap %.6e m, m g / k = %.6e m\n", got, delta);
  EXPECT_NEAR(got / delta, 1.0, 1e-6);
  EXPECT_LT(std::abs(e.particles().vz[0]), 1e-9);
  EXPECT_NEAR(e.measure().die_force[0], m * 9.81, 1e-6 * m * 9.81);
}

TEST(Walls3D, SphereFrustumContactMatchesTheClosedFormAndASampledSurface) {
  // A cone frustum from (R0, 0) to (R1, H), the cavity inside.
  const double r0 = 5 * r, r1 = 8 * r, h = 10 * r;
  const RevolvedProfile w({{0, 0}, {r0, 0}, {r1, h}, {0, h}});
  const double phi = 0.5236;  // azimuth 30°
  const Vec2 rz{5.8 * r, 4 * r};
  Particles3D p = grains({{{rz.x * std::cos(phi), rz.x * std::sin(phi), rz.y}}});
  const Contact3D c = SphereKernel::segment(p, 0, w, 1);
  const double len = std::hypot(r1 - r0, h);
  const Vec2 n{-h / len, (r1 - r0) / len};
  const double distance = dot(rz - Vec2{r0, 0}, n);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, r - distance, 1e-15);
  EXPECT_NEAR(c.normal.x, n.x * std::cos(phi), 1e-12);
  EXPECT_NEAR(c.normal.y, n.x * std::sin(phi), 1e-12);
  EXPECT_NEAR(c.normal.z, n.y, 1e-12);
  // Brute force: the nearest of many points on the frustum's surface.
  double nearest = 1e300;
  const Vec3 centre = p.position(0);
  for (int i = 0; i <= 2000; ++i)
    for (int k = -200; k <= 200; ++k) {
      const double t = i / 2000.0, az = phi + k * 1e-3;
      const double rr = r0 + (r1 - r0) * t, zz = h * t;
      nearest = std::min(nearest, norm(Vec3{rr * std::cos(az), rr * std::sin(az), zz} - centre));
    }
  EXPECT_NEAR(r - c.overlap, nearest, 2e-3 * r);
  // The contact point lies halfway into the overlap along the normal.
  EXPECT_NEAR(norm(c.point - centre), r - 0.5 * c.overlap, 1e-15);
}

TEST(Walls3D, RingContactAtAReflexNode) {
  // A neck: the node (3r, 5r) points into the cavity.
  const RevolvedProfile w({{0, 0},
                           {6 * r, 0},
                           {6 * r, 4 * r},
                           {3 * r, 5 * r},
                           {6 * r, 6 * r},
                           {6 * r, 10 * r},
                           {0, 10 * r}});
  EXPECT_TRUE(w.reflex(3));
  EXPECT_FALSE(w.reflex(1));
  EXPECT_FALSE(w.reflex(2));
  Particles3D p = grains({{{0, 2.05 * r, 5 * r}}});
  const Contact3D c = SphereKernel::ring(p, 0, w, 3);
  ASSERT_TRUE(c.touching);
  EXPECT_NEAR(c.overlap, 0.05 * r, 1e-15);
  EXPECT_NEAR(c.normal.y, -1.0, 1e-12);  // from the ring toward the centre (inward, −radial)
}

TEST(Walls3D, ProfileVolumeAndValidation) {
  const double rr = 2.0, h = 3.0;
  EXPECT_NEAR(RevolvedProfile({{rr, 0}, {rr, h}}).volume(), std::numbers::pi * rr * rr * h, 1e-12);
  EXPECT_NEAR(RevolvedProfile({{rr, 0}, {rr, h}}).volume(0.6, 2.1),
              std::numbers::pi * rr * rr * 1.5, 1e-12);
  const double r0 = 1.0, r1 = 2.5;
  EXPECT_NEAR(RevolvedProfile({{0, 0}, {r0, 0}, {r1, h}, {0, h}}).volume(),
              std::numbers::pi * h * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0, 1e-12);
  EXPECT_THROW(RevolvedProfile({{1, 0}}), std::invalid_argument);
  try {
    RevolvedProfile({{1, 0}, {-1, 1}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r >= 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(RevolvedProfile({{1, 0}, {1, 0}}), std::invalid_argument);
}

TEST(Walls3D, ProfileNodesMoveLinearlyWithinAnAdvance) {
  RevolvedProfile w({{1, 0}, {1, 2}});
  w.begin_motion({{0.5, 0}, {0.8, 2}}, 1.0, 2.0);
  w.move_to(2.0);
  EXPECT_NEAR(w.node(0).x, 0.75, 1e-15);
  EXPECT_NEAR(w.node(1).x, 0.9, 1e-15);
  EXPECT_NEAR(w.segment_velocity(0, 0.5).x, 0.5 * (-0.25 - 0.1), 1e-15);
  w.end_motion();
  EXPECT_EQ(w.node(0).x, 0.5);
  EXPECT_THROW(w.begin_motion({{1, 0}}, 0.0, 1.0), std::invalid_argument);
}

// Fraction of r by which the sphere's centre is closer to the profile than r (0 = touching).
double deepest(const SphereEngine& e) {
  const Vec2 rz = meridian(e.particles().position(0)).rz;
  const RevolvedProfile& w = e.profile();
  double worst = 0.0;
  for (std::size_t s = 0; s < w.segments(); ++s) {
    const Vec2 a = w.node(s), d = w.node(s + 1) - a;
    const double t = std::clamp(dot(rz - a, d) / norm2(d), 0.0, 1.0);
    worst = std::max(worst, (r - norm(rz - (a + d * t))) / r);
  }
  return worst;
}

TEST(Walls3D, ASphereInsideARevolvedProfileStaysInside) {
  Engine3DParams p = thesis_params();
  p.tangential_law = "frictionless";
  p.wall_friction = 0.0;
  SphereEngine e(p);
  e.set_profile({{0, 0}, {5 * r, 0}, {8 * r, 10 * r}, {0, 10 * r}});
  Random rng(7);
  const Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  e.place(grains({{{2 * r, 1 * r, 5 * r}, normalized(v) * 0.3}}));
  const double e0 = e.total_energy();
  double worst = 0.0;
  int bounces = 0;
  bool touching = false;
  for (int k = 0; k < 2000; ++k) {
    e.run(50);
    const Vec2 rz = meridian(e.particles().position(0)).rz;
    ASSERT_TRUE(e.profile().contains(rz)) << "escaped at step " << e.step_count();
    worst = std::max(worst, deepest(e));
    const bool now = e.measure().wall_contacts > 0;
    bounces += now && !touching;
    touching = now;
  }
  std::printf("[ measured ] sphere in a frustum: %d bounces, deepest %.3e r, energy drift %.2e\n",
              bounces, worst, e.total_energy() / e0 - 1.0);
  EXPECT_GT(bounces, 10);
  EXPECT_LT(worst, 0.05);                         // v √(m/k) = 0.027 r for a head-on hit
  EXPECT_NEAR(e.total_energy() / e0, 1.0, 5e-3);  // elastic, frictionless walls

  // Now the wall closes in (radii × 0.7 over the advance): still inside, and pushed inward.
  e.advance_profile({{0, 0}, {3.5 * r, 0}, {5.6 * r, 10 * r}, {0, 10 * r}}, 2e-3);
  EXPECT_TRUE(e.profile().contains(meridian(e.particles().position(0)).rz));
  EXPECT_LT(deepest(e), 0.1);
  EXPECT_EQ(e.profile().node(2).x, 5.6 * r);
}

}  // namespace
}  // namespace mushy::dem3d
