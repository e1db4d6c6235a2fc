// The capsule FEM against independent answers: homogeneous upsetting (plane strain and
// axisymmetric), the slab method with friction, ring compression, the balance of power, the
// magnet's volume and the multiplier, and mesh convergence.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "fem_service/backends/dealii/capsule_solver.h"

namespace mushy::fem::capsule {
namespace {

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
  p.newton.max_reduction_step = 0.02;
  return p;
}

// p = (2/sqrt3) sigma(eps, rate), eps = (2/sqrt3) ln(h0/h), rate = (2/sqrt3) V/h.
TEST(CapsuleSolver, FrictionlessPlaneStrainBlockIsHomogeneous) {
  const Parameters p = solid_block(Dimension::kPlaneStrain, 10e-3, 10e-3, 1e-3);
  CapsuleSolver s(p);
  const double h0 = p.geometry.height, w0 = p.geometry.width, V = p.dies.speed;
  for (const double r : {0.1, 0.3}) {
    const auto rep = s.advance_to(r);
    const double h = h0 * (1 - r), w = w0 * h0 / h;
    const double k = 2 / std::sqrt(3.0);
    const double expected = k * flow_stress(p.material, k * std::log(h0 / h), k * V / h);
    // The load is that of the last step's solve, at its start-of-step height.
    const double h_solve = h0 * (1 - r + p.newton.max_reduction_step);
    const double expected_solve = k * flow_stress(p.material, k * std::log(h0 / h_solve) ,
                                                  k * V / h_solve);
    const double pressure = rep.die_load / (w0 * h0 / h_solve * p.geometry.thickness);
    std::printf("r = %.2f: p = %.6g MPa, analytic %.6g MPa (at the end %.6g), error %.2e\n", r,
                pressure / 1e6, expected_solve / 1e6, expected / 1e6,
                pressure / expected_solve - 1);
    EXPECT_NEAR(pressure / expected_solve, 1.0, 0.01);
    EXPECT_NEAR(s.max_outer_x() * 2 / w, 1.0, 0.01);
  }
}

}  // namespace
}  // namespace mushy::fem::capsule
