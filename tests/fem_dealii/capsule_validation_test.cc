// The capsule FEM against independent answers: homogeneous upsetting (plane strain and
// axisymmetric), the slab method with friction, ring compression, the balance of power, the
// magnet's volume and the multiplier, mesh convergence, save/restore and step cutting.
// Coarse meshes and few steps keep each test within seconds; the numbers are printed so that
// the report can quote them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "fem_service/backends/dealii/capsule_solver.h"

namespace mushy::fem::capsule {
namespace {

const double kRoot3 = std::sqrt(3.0);

Parameters solid_block(Dimension dim, double width, double height, double element) {
  Parameters p;
  p.geometry.dimension = dim;
  p.geometry.width = width;
  p.geometry.height = height;
  p.geometry.cavity_width = 0.0;
  p.geometry.cavity_height = 0.0;
  p.geometry.thickness = 1e-3;
  p.friction.coefficient = 0.0;
  p.mesh.element_size = element;
  p.newton.max_reduction_step = 0.01;
  return p;
}

// The default capsule: a 10 x 10 mm magnet in a 14 x 14 mm capsule, coarse mesh.
Parameters capsule(double element = 1e-3) {
  Parameters p;
  p.mesh.element_size = element;
  p.newton.max_reduction_step = 0.02;
  return p;
}

// The die load's report belongs to the last step's solve, made on the configuration at the
// start of that step: heights are compared there.
double solve_height(const Parameters& p, double r) {
  return p.geometry.height * (1 - r + p.newton.max_reduction_step);
}

// Plane strain, frictionless: p = (2/sqrt3) sigma(eps, rate), eps = (2/sqrt3) ln(h0/h),
// rate = (2/sqrt3) V/h; the width grows as h0/h.
TEST(CapsuleSolver, FrictionlessPlaneStrainBlockMatchesHomogeneousUpsetting) {
  const Parameters p = solid_block(Dimension::kPlaneStrain, 10e-3, 10e-3, 1e-3);
  CapsuleSolver s(p);
  const double h0 = p.geometry.height, w0 = p.geometry.width, V = p.dies.speed;
  for (const double r : {0.1, 0.3}) {
    const auto rep = s.advance_to(r);
    const double hs = solve_height(p, r);
    const double k = 2 / kRoot3;
    const double expected = k * flow_stress(p.material, k * std::log(h0 / hs), k * V / hs);
    const double pressure = rep.die_load / (w0 * h0 / hs * p.geometry.thickness);
    std::printf(
        "plane strain r = %.2f: p = %.5g MPa, analytic %.5g MPa, error %.2e; width "
        "error %.2e\n",
        r, pressure / 1e6, expected / 1e6, pressure / expected - 1,
        2 * s.max_outer_x() / (w0 * h0 / (h0 * (1 - r))) - 1);
    EXPECT_NEAR(pressure / expected, 1.0, 0.01);
    EXPECT_NEAR(2 * s.max_outer_x() / (w0 / (1 - r)), 1.0, 0.01);
  }
}

// Axisymmetric, frictionless: p = sigma(ln(h0/h), V/h) and R = R0 sqrt(h0/h).
TEST(CapsuleSolver, FrictionlessAxisymmetricCylinderMatchesHomogeneousUpsetting) {
  const Parameters p = solid_block(Dimension::kAxisymmetric, 10e-3, 10e-3, 1e-3);
  CapsuleSolver s(p);
  const double h0 = p.geometry.height, r0 = p.geometry.width / 2, V = p.dies.speed;
  for (const double r : {0.1, 0.3}) {
    const auto rep = s.advance_to(r);
    const double hs = solve_height(p, r);
    const double expected = flow_stress(p.material, std::log(h0 / hs), V / hs);
    const double area = std::numbers::pi * r0 * r0 * h0 / hs;
    const double pressure = rep.die_load / area;
    const double radius = r0 * std::sqrt(1 / (1 - r));
    std::printf(
        "axisymmetric r = %.2f: p = %.5g MPa, analytic %.5g MPa, error %.2e; radius "
        "error %.2e\n",
        r, pressure / 1e6, expected / 1e6, pressure / expected - 1, s.max_outer_x() / radius - 1);
    EXPECT_NEAR(pressure / expected, 1.0, 0.01);
    EXPECT_NEAR(s.max_outer_x() / radius, 1.0, 0.01);
  }
}

// Frictionless ring: every radius scales with sqrt(h0/h); the bore grows by 41.4 % at 50 %.
TEST(CapsuleSolver, FrictionlessRingBoreGrowsLikeTheOuterRadius) {
  Parameters p = solid_block(Dimension::kAxisymmetric, 12e-3, 4e-3, 0.5e-3);
  p.geometry.cavity_width = 6e-3;
  p.geometry.through_hole = true;
  p.newton.max_reduction_step = 0.01;
  CapsuleSolver s(p);
  s.advance_to(0.5);
  const double growth = s.min_inner_x() / 3e-3 - 1;
  std::printf("ring at 50 %%: bore growth %.4f (analytic %.4f)\n", growth, std::sqrt(2.0) - 1);
  EXPECT_NEAR(growth, std::sqrt(2.0) - 1, 0.01);
}

// Average pressure with friction factor m against the slab method, early in the stroke (the
// slab method assumes a uniform flow stress k and a thin, wide block):
//   plane strain p/(2k) = 1 + m w/(4h),  axisymmetric p/sigma = 1 + (2/(3 sqrt3)) m R/h.
// The slab method neglects the sticking zone, the non-uniform strain rate (sigma ~ rate^0.11)
// and the shear in the slab; for w/h = 4 these move the answer by a few per cent, so the
// tolerance is 4 %. Barrelling must grow with m.
struct SlabCase {
  Dimension dim;
  double m;
};

double slab_ratio(Dimension dim, double m, double w, double h) {
  return dim == Dimension::kPlaneStrain ? 1 + m * w / (4 * h)
                                        : 1 + 2 / (3 * kRoot3) * m * (w / 2) / h;
}

TEST(CapsuleSolver, FrictionMatchesTheSlabMethodAndBarrels) {
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    double last_barrel = -1.0;
    for (const double m : {0.0, 0.25, 0.5}) {
      Parameters p = solid_block(dim, 16e-3, 4e-3, 0.5e-3);
      p.friction.coefficient = m;
      p.newton.max_reduction_step = 0.01;
      CapsuleSolver s(p);
      const double r = 0.05;
      const auto rep = s.advance_to(r);
      const double h0 = p.geometry.height, hs = solve_height(p, r), V = p.dies.speed;
      const bool ps = dim == Dimension::kPlaneStrain;
      // Contact width from the nodes on the upper die (the block's top face at the solve).
      double top_x = 0.0;
      for (const Vec2 q : s.outer_boundary())
        if (q.y > s.upper_die_height() - 1e-9) top_x = std::max(top_x, q.x);
      // ... scaled back to the solve's configuration (width ~ 1/h, area ~ 1/h).
      const double w = 2 * top_x * h0 * (1 - r) / hs;
      const double area =
          ps ? w * p.geometry.thickness : std::numbers::pi * top_x * top_x * h0 * (1 - r) / hs;
      const double k = ps ? 2 / kRoot3 : 1.0;
      const double flow = k * flow_stress(p.material, k * std::log(h0 / hs), k * V / hs);
      const double ratio = rep.die_load / area / flow;
      const double slab = slab_ratio(dim, m, w, hs);
      const double barrel = s.max_outer_x() - top_x;
      std::printf("%s m = %.2f: p/flow = %.4f, slab %.4f (error %+.2f %%), barrel %.3g mm\n",
                  ps ? "plane strain" : "axisymmetric", m, ratio, slab, 100 * (ratio / slab - 1),
                  barrel * 1e3);
      EXPECT_NEAR(ratio / slab, 1.0, 0.04);
      EXPECT_GT(barrel, last_barrel);
      last_barrel = barrel + 1e-9;
    }
  }
}

// Die power = plastic + friction + magnet power, at every converged increment, to 0.5 %.
TEST(CapsuleSolver, PowerBalancesAtEveryIncrement) {
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    Parameters p = capsule();
    p.geometry.dimension = dim;
    CapsuleSolver s(p);
    for (int k = 1; k <= 4; ++k) {
      const auto rep = s.advance_to(0.05 * k);
      const double sum = rep.plastic_power + rep.friction_power + rep.magnet_power;
      EXPECT_GT(rep.friction_power, 0.0);
      EXPECT_NEAR(sum / rep.die_power, 1.0, 0.005)
          << "die " << rep.die_power << " W, plastic " << rep.plastic_power << ", friction "
          << rep.friction_power << ", magnet " << rep.magnet_power;
      if (k == 4)
        std::printf(
            "power balance (%s, 20 %%): die %.6g W, plastic %.6g, friction %.6g, "
            "magnet %.3g; error %.2e\n",
            dim == Dimension::kPlaneStrain ? "plane strain" : "axisymmetric", rep.die_power,
            rep.plastic_power, rep.friction_power, rep.magnet_power, sum / rep.die_power - 1);
    }
  }
}

// The magnet's volume stays constant over a 50 % stroke (to 1e-4), the interface keeps its
// node count, and the multiplier approaches the capsule's mean normal stress on the cavity
// wall (from the wall cells' mean stresses: a first-order recovery, so the gap must shrink
// with the mesh: 1 mm vs 0.5 mm, measured at 30 % and 50 %).
TEST(CapsuleSolver, MagnetVolumeIsHeldAndTheMultiplierIsTheWallStress) {
  double gap[2][2];
  for (int mesh = 0; mesh < 2; ++mesh) {
    Parameters p = capsule(mesh == 0 ? 1e-3 : 0.5e-3);
    p.newton.max_reduction_step = 0.025;
    CapsuleSolver s(p);
    const double v0 = s.magnet_volume();
    const std::size_t nodes = s.interface_polygon().size();
    EXPECT_NEAR(v0, 10e-3 * 10e-3 * 1e-3, 1e-15);
    double worst = 0.0;
    for (int k = 1; k <= 10; ++k) {
      const auto rep = s.advance_to(0.05 * k);
      worst = std::max(worst, std::abs(rep.magnet_volume / v0 - 1));
      EXPECT_EQ(s.interface_polygon().size(), nodes);
      EXPECT_GT(rep.magnet_pressure, 0.0);
      if (k == 6 || k == 10) {
        const double wall = s.cavity_wall_normal_stress();
        gap[mesh][k == 10] = std::abs(wall / s.lambda() - 1);
        std::printf(
            "mesh %.1f mm at %d %%: lambda %.5g MPa, wall normal stress %.5g MPa "
            "(%+.2f %%); capsule volume %.5f of initial\n",
            p.mesh.element_size * 1e3, 5 * k, s.lambda() / 1e6, wall / 1e6,
            100 * (wall / s.lambda() - 1), rep.capsule_volume / (14e-3 * 14e-3 * 1e-3 - v0));
      }
    }
    std::printf("magnet volume drift over 50 %%: %.2e\n", worst);
    EXPECT_LT(worst, 1e-4);
  }
  for (int at = 0; at < 2; ++at) {
    EXPECT_LT(gap[1][at], gap[0][at]);
    EXPECT_LT(gap[1][at], 0.10);
  }
}

// Load and magnet pressure at 10 % on three meshes (h, h/2, h/4): the differences shrink, and
// the observed order log2(|f1 - f2| / |f2 - f3|) is printed.
TEST(CapsuleSolver, LoadAndPressureConvergeUnderMeshRefinement) {
  double load[3], pres[3];
  const double sizes[3] = {2e-3, 1e-3, 0.5e-3};
  for (int i = 0; i < 3; ++i) {
    Parameters p = capsule(sizes[i]);
    p.geometry.width = p.geometry.height = 16e-3;
    p.newton.max_reduction_step = 0.025;
    CapsuleSolver s(p);
    const auto rep = s.advance_to(0.1);
    load[i] = rep.die_load;
    pres[i] = rep.magnet_pressure;
  }
  const double order_load = std::log2(std::abs(load[0] - load[1]) / std::abs(load[1] - load[2]));
  const double order_p = std::log2(std::abs(pres[0] - pres[1]) / std::abs(pres[1] - pres[2]));
  std::printf(
      "mesh 2/1/0.5 mm: load %.6g %.6g %.6g N (order %.2f); magnet pressure %.6g %.6g "
      "%.6g MPa (order %.2f)\n",
      load[0], load[1], load[2], order_load, pres[0] / 1e6, pres[1] / 1e6, pres[2] / 1e6, order_p);
  EXPECT_LT(std::abs(load[1] - load[2]), std::abs(load[0] - load[1]));
  EXPECT_LT(std::abs(pres[1] - pres[2]), std::abs(pres[0] - pres[1]));
  EXPECT_LT(std::abs(load[2] / load[1] - 1), 0.03);
}

// Redoing an increment after restore gives the same answer; a prescribed cavity pressure equal
// to the multiplier's reproduces the constrained motion.
TEST(CapsuleSolver, SaveRestoreRedoesAnIncrementExactly) {
  CapsuleSolver s(capsule());
  s.advance_to(0.04);
  const auto snap = s.save();
  const auto a = s.advance_to(0.08);
  const auto poly_a = s.interface_polygon();
  s.restore(*snap);
  EXPECT_DOUBLE_EQ(s.reduction(), 0.04);
  const auto b = s.advance_to(0.08);
  EXPECT_NEAR(a.die_load, b.die_load, 1e-9 * a.die_load);
  EXPECT_NEAR(a.magnet_pressure, b.magnet_pressure, 1e-9 * a.magnet_pressure);
  const auto poly_b = s.interface_polygon();
  ASSERT_EQ(poly_a.size(), poly_b.size());
  for (std::size_t i = 0; i < poly_a.size(); ++i) {
    EXPECT_NEAR(poly_a[i].x, poly_b[i].x, 1e-12);
    EXPECT_NEAR(poly_a[i].y, poly_b[i].y, 1e-12);
  }
}

TEST(CapsuleSolver, PrescribedPressureReproducesTheConstrainedRun) {
  CapsuleSolver held(capsule());
  const auto a = held.advance_to(0.02);
  CapsuleSolver driven(capsule());
  const auto b = driven.advance_to(0.02, a.magnet_pressure);
  EXPECT_DOUBLE_EQ(b.magnet_pressure, a.magnet_pressure);
  EXPECT_NEAR(b.die_load / a.die_load, 1.0, 1e-3);
  EXPECT_NEAR(driven.magnet_volume() / held.magnet_volume(), 1.0, 1e-4);
  // A lower pressure lets the cavity collapse: its volume must shrink.
  CapsuleSolver soft(capsule());
  soft.advance_to(0.02, 0.5 * a.magnet_pressure);
  EXPECT_LT(soft.magnet_volume(), held.magnet_volume() * (1 - 1e-4));
}

// Inclined dies (concave 5 deg, convex -2 deg): the stroke runs, the power balances, and the
// magnet keeps its volume.
TEST(CapsuleSolver, InclinedDiesRunAndBalance) {
  for (const double deg : {5.0, -2.0}) {
    Parameters p = capsule();
    p.dies.angle = deg * std::numbers::pi / 180;
    CapsuleSolver s(p);
    const double v0 = s.magnet_volume();
    const auto rep = s.advance_to(0.2);
    const double sum = rep.plastic_power + rep.friction_power + rep.magnet_power;
    std::printf(
        "die angle %+.0f deg at 20 %%: load %.5g N, magnet %.4g MPa, balance %.2e, "
        "quality %.3f\n",
        deg, rep.die_load, rep.magnet_pressure / 1e6, sum / rep.die_power - 1, rep.mesh_quality);
    EXPECT_NEAR(sum / rep.die_power, 1.0, 0.005);
    EXPECT_NEAR(s.magnet_volume() / v0, 1.0, 1e-6);
  }
}

TEST(CapsuleSolver, AFailingStepIsCutThenStopsWithAMessage) {
  Parameters p = capsule();
  p.newton.max_iterations = 2;
  p.newton.max_cuts = 2;
  CapsuleSolver s(p);
  try {
    s.advance_to(0.1);
    FAIL() << "expected a failure";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fem.max_cuts"), std::string::npos) << e.what();
  }
  EXPECT_DOUBLE_EQ(s.reduction(), 0.0);  // left at the start of the failing step
}

TEST(CapsuleSolver, BadParametersAreRejectedBeforeAnySolve) {
  const auto rejects = [](auto edit, const std::string& key) {
    Parameters p = capsule();
    edit(p);
    try {
      CapsuleSolver s(p);
      ADD_FAILURE() << "accepted bad " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  rejects([](Parameters& p) { p.geometry.cavity_width = 20e-3; }, "geometry.magnet_width");
  rejects([](Parameters& p) { p.material.flow_stress_constant = 0; }, "fem.flow_stress_constant");
  rejects([](Parameters& p) { p.dies.angle = 0.5; }, "fem.die_angle");
  rejects([](Parameters& p) { p.material.compressibility = -1; }, "fem.compressibility");
}

}  // namespace
}  // namespace mushy::fem::capsule
