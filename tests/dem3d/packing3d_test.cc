// Initial disposition (spec section 5): the HCP lattice, random orientations (A = π/4), and a
// packing of spheres in a cylinder reaching its target solid fraction with bounded overlap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dem_service/engine3d/hcp_lattice.h"
#include "dem_service/metrics/metrics3d.h"
#include "fixture3d.h"

namespace mushy::dem3d {
namespace {

TEST(Lattice3D, HcpSitesHaveTheCloseBackedNeighbourDistanceAndDensity) {
  const double d = 1.0;
  const auto sites = hcp_sites(d, 6.0, 0.0, 12.0);
  // Nearest neighbours at d, twelve of them for a site deep inside.
  double nearest = 1e300;
  int twelve = 0;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    if (std::hypot(sites[i].x, sites[i].y) > 3.0 || std::abs(sites[i].z - 6.0) > 3.0) continue;
    int close = 0;
    for (std::size_t j = 0; j < sites.size(); ++j)
      if (j != i) {
        const double dist = norm(sites[j] - sites[i]);
        nearest = std::min(nearest, dist);
        close += dist < 1.0001 * d;
      }
    twelve += close == 12;
    EXPECT_EQ(close, 12);
  }
  EXPECT_NEAR(nearest, d, 1e-12);
  EXPECT_GT(twelve, 10);
  // Number density of HCP: √2 / d³ per unit volume, up to the boundary.
  const double volume = std::numbers::pi * 36.0 * 12.0;
  EXPECT_NEAR(sites.size() / volume, std::sqrt(2.0), 0.15 * std::sqrt(2.0));
}

TEST(Alignment3D, RandomOrientationsGivePiOverFour) {
  Random rng(11);
  const std::size_t n = 20000;
  Particles3D p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.set_orientation(i, random_orientation(rng));
  // σ of |sin φ| is √(2/3 − π²/16) ≈ 0.223: 4σ/√n.
  const double tol = 4.0 * std::sqrt(2.0 / 3.0 - std::numbers::pi * std::numbers::pi / 16.0) /
                     std::sqrt(double(n));
  const double a = alignment_3d(p);
  std::printf("[ measured ] A of %zu random orientations: %.5f (pi/4 = %.5f, tolerance %.4f)\n", n,
              a, std::numbers::pi / 4, tol);
  EXPECT_NEAR(a, std::numbers::pi / 4.0, tol);
  // And the quaternions are unit and the axes uniform: the mean of e_z² is 1/3.
  double ez2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) ez2 += p.axis(i).z * p.axis(i).z;
  EXPECT_NEAR(ez2 / n, 1.0 / 3.0, 4.0 * std::sqrt(4.0 / 45.0) / std::sqrt(double(n)));
}

TEST(Alignment3D, AxesAlongAndAcrossTheStroke) {
  Particles3D p;
  p.resize(2);
  EXPECT_NEAR(alignment_3d(p), 0.0, 1e-15);  // identity: the axis is z, the stroke direction
  p.set_orientation(0, Quaternion::from_axis_angle({1, 0, 0}, std::numbers::pi / 2));
  p.set_orientation(1, Quaternion::from_axis_angle({0, 1, 0}, std::numbers::pi / 2));
  EXPECT_NEAR(alignment_3d(p), 1.0, 1e-15);
}

Engine3DParams packing_params(double fraction, std::uint32_t n) {
  Engine3DParams p = testing::thesis_params();
  p.count = n;
  p.solid_fraction = fraction;
  p.safety = 0.5;
  p.packing_max_steps = 100000;
  return p;
}

void check_packing(const SphereEngine& e, const PackingResult3D& r, double fraction, double radius,
                   double height) {
  EXPECT_TRUE(r.converged) << "residual " << r.residual_force;
  EXPECT_NEAR(r.solid_fraction, fraction, 1e-9);  // grains over the walls' own volume
  EXPECT_LT(r.max_overlap, 0.02);
  const auto& p = e.particles();
  const double b = r.minor_semi_axis;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(std::hypot(p.x[i], p.y[i]), radius - 0.98 * b) << "grain " << i;
    EXPECT_GT(p.z[i], 0.98 * b);
    EXPECT_LT(p.z[i], height - 0.98 * b);
  }
  EXPECT_NEAR(r.alignment, std::numbers::pi / 4, 4 * 0.223 / std::sqrt(double(p.size())));
}

// Issue 17: 4294967295 growth stages made stages + 1 wrap to 0 (SIGFPE in the schedule); the
// engine takes the schema's range [1, 1000].
TEST(Packing3D, GrowthStagesAreTakenInTheSchemasRange) {
  Engine3DParams p = packing_params(0.4, 10);
  for (const std::uint32_t stages : {0u, 1001u, 4294967295u}) {
    p.packing_stages = stages;
    try {
      SphereEngine e(p);
      ADD_FAILURE() << stages << " growth stages accepted";
    } catch (const std::invalid_argument& x) {
      EXPECT_EQ(std::string(x.what()),
                "packing.growth_stages = " + std::to_string(stages) + ": must be in [1, 1000]");
    }
  }
  p.packing_stages = 1000;
  EXPECT_NO_THROW(SphereEngine{p});
}

TEST(Packing3D, HcpInACylinderReachesTheTargetSolidFraction) {
  const double radius = 2e-3, height = 4e-3;
  SphereEngine e(packing_params(0.4, 400));
  const PackingResult3D r = e.pack_cylinder(radius, height);
  std::printf(
      "[ measured ] HCP quench, 400 spheres at 0.40: spacing %.3f r, initial overlap %.3f r, "
      "%llu steps, final max overlap %.2e r, residual %.1e, %.2f s\n",
      r.lattice_spacing / r.minor_semi_axis, r.initial_max_overlap,
      static_cast<unsigned long long>(r.steps), r.max_overlap, r.residual_force, r.wall_time);
  check_packing(e, r, 0.4, radius, height);
}

// The thesis's chapter-6 billet: 357 spheres at 57 %. The lattice has to squeeze (spacing
// below 2r) and the quench pushes the grains apart.
TEST(Packing3D, HcpWithInitialOverlapsRelaxesTheThesisWay) {
  const double radius = 2e-3, height = 4e-3;
  SphereEngine e(packing_params(0.57, 357));
  const PackingResult3D r = e.pack_cylinder(radius, height);
  std::printf(
      "[ measured ] HCP quench, 357 spheres at 0.57: spacing %.3f r, initial overlap %.3f r, "
      "%llu steps, final max overlap %.2e r, residual %.1e, %.2f s\n",
      r.lattice_spacing / r.minor_semi_axis, r.initial_max_overlap,
      static_cast<unsigned long long>(r.steps), r.max_overlap, r.residual_force, r.wall_time);
  EXPECT_GT(r.initial_max_overlap, 0.05);  // the lattice had to squeeze
  check_packing(e, r, 0.57, radius, height);
}

// Random centres grown in stages: no lattice order at all. For spheres in this small cylinder
// it jams near 0.55 (random close packing with the walls' loose layer), below the lattice's
// 0.57; its purpose is random orientation at high fraction for elongated grains.
TEST(Packing3D, GrowAndRelaxPacksRandomCentres) {
  const double radius = 2e-3, height = 4e-3;
  Engine3DParams p = packing_params(0.5, 400);
  p.packing = PackingMethod3D::kGrowRelax;
  SphereEngine e(p);
  const PackingResult3D r = e.pack_cylinder(radius, height);
  std::printf(
      "[ measured ] grow-relax, 400 spheres at 0.50: %llu steps, max overlap %.2e r, "
      "residual %.1e, %.2f s\n",
      static_cast<unsigned long long>(r.steps), r.max_overlap, r.residual_force, r.wall_time);
  check_packing(e, r, 0.5, radius, height);
}

}  // namespace
}  // namespace mushy::dem3d
