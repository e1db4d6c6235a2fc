// sphere_integrator.h against the general per-grain step (symplectic Euler + rotate_rigid_body):
// bit for bit on random states, including grains turning past the series' limit, grains at rest
// and grains whose inertia is not isotropic (which the fast loop leaves to the general routine).
// And the allocator of the grain arrays (staggered_allocator.h): large arrays start at different
// offsets within a page.
#include "dem_service/engine3d/sphere_integrator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>

#include "support/random.h"

namespace mushy::dem3d {
namespace {

Particles3D random_grains(std::size_t n, std::uint64_t seed) {
  Random rng(seed);
  Particles3D p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.set_position(i, {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    p.set_velocity(i, {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    p.set_orientation(i, normalized(Quaternion{rng.uniform(-1, 1), rng.uniform(-1, 1),
                                               rng.uniform(-1, 1), rng.uniform(-1, 1)}));
    // Angular speeds from 0 to far past the series' limit (θ² = 1e-6 at |ω| = 1e3 for dt 1e-6).
    const double w = i % 7 == 0 ? 0.0 : std::pow(10.0, rng.uniform(-3.0, 5.0));
    p.set_omega(i,
                normalized(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}) * w);
    p.fx[i] = rng.uniform(-1, 1), p.fy[i] = rng.uniform(-1, 1), p.fz[i] = rng.uniform(-1, 1);
    p.tx[i] = rng.uniform(-1, 1), p.ty[i] = rng.uniform(-1, 1), p.tz[i] = rng.uniform(-1, 1);
    // Runs of equal grains (the integrator keeps Δt / m and Δt / I while they repeat).
    p.mass[i] = i % 3 == 0 ? rng.uniform(0.5, 2.0) : p.mass[i - 1];
    p.i_perp[i] = p.i_axis[i] = i % 3 == 0 ? rng.uniform(0.1, 1.0) : p.i_perp[i - 1];
    if (i % 11 == 3) p.i_axis[i] = 0.7 * p.i_perp[i];  // not isotropic
  }
  return p;
}

// Engine3D's general loop (engine3d_motion_impl.h), per grain.
void integrate_general(Particles3D& p, double dt) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double inv_m = dt / p.mass[i];
    p.vx[i] += p.fx[i] * inv_m;
    p.vy[i] += p.fy[i] * inv_m;
    p.vz[i] += p.fz[i] * inv_m;
    p.x[i] += p.vx[i] * dt;
    p.y[i] += p.vy[i] * dt;
    p.z[i] += p.vz[i] * dt;
    Quaternion q = p.orientation(i);
    Vec3 w = p.omega(i);
    rotate_rigid_body(q, w, p.torque(i), p.inertia(i), dt);
    p.set_orientation(i, q);
    p.set_omega(i, w);
  }
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(SphereIntegrator, IsBitIdenticalToTheGeneralStepOverManySteps) {
  Particles3D fast = random_grains(5000, 42), general = fast;
  std::size_t left = 0;
  for (int step = 0; step < 20; ++step) {
    left += integrate_spheres_fast(fast, 1e-6);
    integrate_general(general, 1e-6);
  }
  EXPECT_GT(left, 0u);  // the general routine's share was exercised
  auto ff = fast.fields(), fg = general.fields();
  for (std::size_t k = 0; k < ff.size(); ++k)
    for (std::size_t i = 0; i < fast.size(); ++i)
      ASSERT_TRUE(same_bits((*ff[k])[i], (*fg[k])[i]))
          << "field " << k << " grain " << i << ": " << (*ff[k])[i] << " vs " << (*fg[k])[i];
}

TEST(SphereIntegrator, LeavesNothingToTheGeneralRoutineForSlowSpheres) {
  Particles3D p = random_grains(1000, 7);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.i_axis[i] = p.i_perp[i];
    p.set_omega(i, p.omega(i) * 1e-4 / (norm(p.omega(i)) + 1e-300));
  }
  EXPECT_EQ(integrate_spheres_fast(p, 1e-6), 0u);
}

TEST(StaggeredAllocator, LargeArraysStartAtDifferentOffsetsInAPage) {
  Particles3D p;
  p.resize(62400);  // 488 KiB per array: each its own mmap under glibc's default allocator
  std::set<std::uintptr_t> offsets;
  for (const auto* f : p.fields())
    offsets.insert(reinterpret_cast<std::uintptr_t>(f->data()) % 4096);
  EXPECT_EQ(offsets.size(), p.fields().size());
  Particles3D q = p;  // copies are staggered too, and compare equal
  EXPECT_EQ(q.x, p.x);
}

}  // namespace
}  // namespace mushy::dem3d
