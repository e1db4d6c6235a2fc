// The analytic capsule backend: constant cavity area, homogeneous or barrelled sides.
#include "fem_service/backends/kinematic/kinematic_backend.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "proto/wire/interface_kind.h"
#include "proto/wire/progress.h"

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

double area(const v1::InterfaceState& s) {
  double a2 = 0.0;
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a2 += s.coords(2 * i) * s.coords(2 * j + 1) - s.coords(2 * j) * s.coords(2 * i + 1);
  }
  return 0.5 * a2;
}

// Two-way: the viscous capsule. At the hold pressure the cavity keeps its volume (the one-way
// motion exactly); above it the volume grows by Δt (p − p_hold)/μ per increment.
TEST(KinematicBackend, PrescribedPressureChangesTheVolumeAtTheViscousRate) {
  auto s = setup(0.3, 16);
  s.mutable_kinematic()->set_hold_pressure(20e6);
  s.mutable_kinematic()->set_capsule_viscosity(1e10);
  KinematicBackend one_way, held, pushed;
  const double a0 = area(one_way.setup(s));
  held.setup(s);
  pushed.setup(s);
  wire::Progress quiet;
  const double dt = 0.5 * 10e-3 / 1e-3 / 50;  // s per increment
  for (std::uint32_t k = 1; k <= 5; ++k) {
    v1::FemAdvance a;
    a.set_increment(k);
    const auto ref = one_way.advance(a, quiet);
    EXPECT_EQ(ref.magnet_pressure(), 20e6);  // one-way reports the holding pressure
    a.set_prescribed_pressure(20e6);
    const auto h = held.advance(a, quiet);
    for (int i = 0; i < ref.coords_size(); ++i) EXPECT_EQ(h.coords(i), ref.coords(i));
    a.set_prescribed_pressure(25e6);
    const auto p = pushed.advance(a, quiet);
    // x stretched by J: the area is J times the volume-keeping one (the polygon of a barrelled
    // side is not exactly w0 h0, hence the ratio to it).
    EXPECT_NEAR(area(p) / area(ref), 1.0 + k * dt * 5e6 / 1e10, 1e-12);
    EXPECT_NEAR(area(ref) / a0, 1.0, 1e-3);
    EXPECT_EQ(p.magnet_pressure(), 25e6);
    EXPECT_EQ(p.upper_die(), ref.upper_die());  // the dies are prescribed either way
  }
}

TEST(KinematicBackend, UniformSegmentPressureIsThePrescribedPressureAndStateRestores) {
  auto s = setup(0.0, 8);
  s.mutable_kinematic()->set_hold_pressure(10e6);
  s.mutable_kinematic()->set_capsule_viscosity(1e9);
  KinematicBackend uniform, segments;
  const auto s0 = uniform.setup(s);
  segments.setup(s);
  wire::Progress quiet;
  v1::FemAdvance a;
  a.set_increment(1);
  a.set_prescribed_pressure(12e6);
  const auto u = uniform.advance(a, quiet);
  v1::FemAdvance b;
  b.set_increment(1);
  for (int i = 0; i < s0.coords_size() / 2; ++i) b.add_segment_pressure(12e6);
  const auto saved = segments.save();
  const auto v = segments.advance(b, quiet);
  for (int i = 0; i < u.coords_size(); ++i) EXPECT_DOUBLE_EQ(v.coords(i), u.coords(i));
  // Redo from the saved state: the same interface (the volume ratio is part of the state).
  segments.restore(*saved);
  const auto w = segments.advance(b, quiet);
  for (int i = 0; i < u.coords_size(); ++i) EXPECT_EQ(w.coords(i), v.coords(i));
  b.add_segment_pressure(1.0);  // one too many
  segments.restore(*saved);
  EXPECT_THROW(segments.advance(b, quiet), std::invalid_argument);
  a.add_segment_pressure(1.0);  // both kinds at once
  EXPECT_THROW(uniform.advance(a, quiet), std::invalid_argument);
  // A runaway pressure is a numerical error, not a silently inverted cavity.
  KinematicBackend runaway;
  runaway.setup(s);
  v1::FemAdvance c;
  c.set_increment(1);
  c.set_prescribed_pressure(-1e12);
  EXPECT_THROW(runaway.advance(c, quiet), std::runtime_error);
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
  s.mutable_geometry()->set_dimension(v1::DIMENSION_UNSPECIFIED);
  EXPECT_THROW(b.setup(s), std::invalid_argument);
}

double revolved(const v1::InterfaceState& s) {
  // Independent of the backend's clipping: the right half's nodes (x >= 0, the axis points are
  // nodes when nodes_per_side is even), frusta between consecutive ones.
  double v = 0.0;
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double r0 = s.coords(2 * i), r1 = s.coords(2 * j), z0 = s.coords(2 * i + 1),
                 z1 = s.coords(2 * j + 1);
    if (r0 < 0.0 || r1 < 0.0) continue;
    // −π (r0² + r0 r1 + r1²)/3 × dz: counter-clockwise, the outer wall goes up, the axis is r = 0.
    v -= std::numbers::pi * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0 * (z1 - z0);
  }
  return -v;
}

// Axisymmetric compression of a cylindrical cavity: the revolved volume is kept exactly when the
// sides are straight and converges with the nodes when they barrel; the radius grows as √q.
TEST(KinematicBackend, AxisymmetricCylinderKeepsItsVolume) {
  auto s = setup(0.0, 16);
  s.mutable_geometry()->set_dimension(v1::DIMENSION_AXISYMMETRIC);
  KinematicBackend b;
  const auto s0 = b.setup(s);
  const double v0 = std::numbers::pi * 25e-6 * 10e-3;
  EXPECT_NEAR(s0.magnet_volume() / v0, 1.0, 1e-12);
  EXPECT_NEAR(revolved(s0) / v0, 1.0, 1e-12);
  const auto st = b.state_at(50, 0.5);
  EXPECT_NEAR(st.magnet_volume() / v0, 1.0, 1e-12);
  EXPECT_NEAR(width_at_mid_height(st), 10e-3 * std::sqrt(2.0), 1e-12);
  double err_coarse = 0.0, err_fine = 0.0;
  for (std::uint32_t nodes : {8u, 64u}) {
    auto sb = setup(0.6, nodes);
    sb.mutable_geometry()->set_dimension(v1::DIMENSION_AXISYMMETRIC);
    KinematicBackend k;
    k.setup(sb);
    const auto bulged = k.state_at(50, 0.5);
    EXPECT_NEAR(bulged.magnet_volume() / revolved(bulged), 1.0, 1e-12);
    (nodes == 8 ? err_coarse : err_fine) = std::abs(bulged.magnet_volume() / v0 - 1.0);
  }
  EXPECT_LT(err_fine, err_coarse / 30.0);  // second order in the node spacing (64 = 8 × 8)
  EXPECT_LT(err_fine, 1e-3);
}

// Protocol version 2: the axisymmetric interface is the meridian profile, from the axis at the
// bottom to the axis at the top (axis points added for an odd nodes_per_side), open, m − 1
// segments; per-segment pressures are one per segment of it.
TEST(KinematicBackend, AxisymmetricInterfaceIsTheMeridianProfile) {
  for (std::uint32_t nodes : {7u, 8u}) {
    auto s = setup(0.3, nodes);
    s.mutable_geometry()->set_dimension(v1::DIMENSION_AXISYMMETRIC);
    s.mutable_kinematic()->set_hold_pressure(10e6);
    s.mutable_kinematic()->set_capsule_viscosity(1e9);
    KinematicBackend b, c;
    const auto s0 = b.setup(s);
    c.setup(s);
    const int m = s0.coords_size() / 2;
    EXPECT_TRUE(s0.meridian());
    EXPECT_EQ(m, static_cast<int>(2 * nodes + (nodes % 2 ? 2 : 1))) << nodes;
    EXPECT_EQ(s0.segments_size(), 2 * (m - 1));
    EXPECT_NO_THROW(wire::check_interface_kind(s0, true, "kinematic"));
    EXPECT_EQ(s0.coords(0), 0.0);
    EXPECT_EQ(s0.coords(1), 0.0);
    EXPECT_EQ(s0.coords(2 * m - 2), 0.0);
    EXPECT_EQ(s0.coords(2 * m - 1), 10e-3);
    for (int k = 0; k < m; ++k) EXPECT_GE(s0.coords(2 * k), 0.0);
    EXPECT_NEAR(width_at_mid_height(s0), 10e-3, 1e-15);  // the radius, reached at the side
    wire::Progress quiet;
    v1::FemAdvance a, p;
    a.set_increment(1);
    p.set_increment(1);
    p.set_prescribed_pressure(12e6);
    for (int k = 0; k + 1 < m; ++k) a.add_segment_pressure(12e6);
    const auto u = b.advance(p, quiet);
    const auto v = c.advance(a, quiet);
    EXPECT_TRUE(v.meridian());
    for (int i = 0; i < u.coords_size(); ++i) EXPECT_DOUBLE_EQ(v.coords(i), u.coords(i));
    a.set_increment(2);
    a.add_segment_pressure(12e6);  // one per node is one too many
    EXPECT_THROW(c.advance(a, quiet), std::invalid_argument);
  }
}

}  // namespace
}  // namespace mushy::fem
