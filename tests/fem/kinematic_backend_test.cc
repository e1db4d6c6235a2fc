// The analytic capsule backend: constant cavity area, homogeneous or barrelled sides.
#include "fem_service/backends/kinematic/kinematic_backend.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mushy::fem {
namespace {

v1::FemSetup setup(double barrelling, std::uint32_t nodes) {
  v1::FemSetup s;
  s.set_backend("kinematic");
  s.mutable_geometry()->set_dimension(v1::DIMENSION_PLANE_STRAIN);
  s.mutable_geometry()->set_magnet_width(10e-3);
  s.mutable_geometry()->set_magnet_height(10e-3);
  s.mutable_geometry()->set_thickness(1e-3);
  s.mutable_stroke()->set_final_reduction(0.5);
  s.mutable_stroke()->set_die_speed(1e-3);
  s.mutable_stroke()->set_increments(50);
  s.mutable_kinematic()->set_barrelling(barrelling);
  s.mutable_kinematic()->set_nodes_per_side(nodes);
  return s;
}

double width_at_mid_height(const v1::InterfaceState& s) {
  double w = 0.0;
  for (int i = 0; i < s.coords_size() / 2; ++i) w = std::max(w, std::abs(s.coords(2 * i)));
  return 2 * w;
}

TEST(KinematicBackend, HomogeneousUpsettingKeepsAreaAndWidensAsHeightFalls) {
  KinematicBackend b;
  b.setup(setup(0.0, 16));
  const v1::InterfaceState s = b.state_at(50, 0.5);
  EXPECT_NEAR(s.magnet_volume(), 1e-4 * 1e-3, 1e-18);
  EXPECT_NEAR(width_at_mid_height(s), 20e-3, 1e-15);  // w = w0 h0 / h
  EXPECT_NEAR(s.upper_die(), 5e-3, 1e-15);
}

TEST(KinematicBackend, BarrellingBulgesTheSidesAndConvergesToTheExactArea) {
  // The sides are parabolas of exact area w0 h0; the polygon through their nodes approaches
  // it from below as O(1/n²).
  double last_error = 1.0;
  for (std::uint32_t n : {4u, 8u, 16u, 32u}) {
    KinematicBackend b;
    b.setup(setup(0.5, n));
    const v1::InterfaceState s = b.state_at(50, 0.5);
    const double error = 1.0 - s.magnet_volume() / 1e-7;
    EXPECT_GT(error, 0.0);
    if (n > 4) {
      EXPECT_NEAR(last_error / error, 4.0, 0.5) << n;
    }
    last_error = error;
  }
  KinematicBackend flat, bulged;
  flat.setup(setup(0.0, 16));
  bulged.setup(setup(0.5, 16));
  EXPECT_GT(width_at_mid_height(bulged.state_at(50, 0.5)),
            width_at_mid_height(flat.state_at(50, 0.5)));
}

TEST(KinematicBackend, BadSetupIsRefusedWithTheKey) {
  KinematicBackend b;
  auto s = setup(0.0, 16);
  s.mutable_kinematic()->set_barrelling(2.0);
  try {
    b.setup(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fem.barrelling"), std::string::npos);
  }
  s = setup(0.0, 16);
  s.mutable_geometry()->set_dimension(v1::DIMENSION_AXISYMMETRIC);
  EXPECT_THROW(b.setup(s), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::fem
