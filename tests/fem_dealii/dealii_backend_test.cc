// The dealii backend behind the FEM contract: setup checks, the interface it reports, and
// save/restore through the FemBackend interface.
#include "fem_service/backends/dealii/dealii_backend.h"

#include <gtest/gtest.h>

#include <cmath>

#include "fem_service/backends/dealii/capsule_solver.h"
#include "fem_service/fem_service.h"
#include "proto/wire/interface_kind.h"

namespace mushy::fem {
namespace {

v1::FemSetup default_setup() {
  v1::FemSetup s;
  s.set_backend("dealii");
  auto* g = s.mutable_geometry();
  g->set_dimension(v1::DIMENSION_PLANE_STRAIN);
  g->set_magnet_width(10e-3);
  g->set_magnet_height(10e-3);
  g->set_thickness(1e-3);
  auto* st = s.mutable_stroke();
  st->set_final_reduction(0.1);
  st->set_die_speed(1e-3);
  st->set_increments(5);
  auto* d = s.mutable_dealii();
  d->set_flow_stress_constant(105e6);
  d->set_strain_hardening_exponent(0.1);
  d->set_strain_rate_exponent(0.11);
  d->set_strain_floor(0.01);
  d->set_cutoff_strain_rate(1e-3);
  d->set_compressibility(1e-4);
  d->set_friction_law(v1::FRICTION_LAW_FRICTION_FACTOR);
  d->set_friction(0.25);
  d->set_friction_regularisation(0.01);
  d->set_die_angle(0.0);
  d->set_capsule_volume_rate(0.5);
  d->set_element_size(1e-3);
  d->set_min_mesh_quality(0.05);
  d->set_velocity_tolerance(1e-6);
  d->set_force_tolerance(1e-6);
  d->set_max_iterations(40);
  d->set_direct_iterations(3);
  d->set_max_cuts(6);
  d->set_max_reduction_step(0.01);
  d->set_remesh_quality(0.3);
  d->set_remesh_min_angle(0.26);
  d->set_max_remeshes(20);
  d->set_remesh_volume_tolerance(1e-9);
  d->set_mesher("gmsh");
  return s;
}

// DealiiBackend caps deal.II at one thread for the whole process; the other suites in this
// binary (run in one process outside ctest) keep deal.II's default.
struct DefaultThreadsAfterwards {
  ~DefaultThreadsAfterwards() { capsule::set_thread_limit(0); }
};

double polygon_area(const v1::InterfaceState& s) {
  double a2 = 0.0;
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a2 += s.coords(2 * i) * s.coords(2 * j + 1) - s.coords(2 * j) * s.coords(2 * i + 1);
  }
  return a2 / 2;
}

TEST(DealiiBackend, WallThicknessFollowsTheCapsuleVolumeRate) {
  const double t = wall_thickness_for(0.5, 10e-3, 10e-3, false);
  EXPECT_NEAR((10e-3 + 2 * t) * (10e-3 + 2 * t), 2 * 100e-6, 1e-15);
  const double ta = wall_thickness_for(0.3, 10e-3, 5e-3, true);
  EXPECT_NEAR((10e-3 + 2 * ta) * (10e-3 + 2 * ta) * (5e-3 + 2 * ta) * 0.7, 100e-6 * 5e-3, 1e-15);
}

TEST(DealiiBackend, ReportsACounterClockwiseInterfaceOfConstantVolumeAndCount) {
  const DefaultThreadsAfterwards restore;
  DealiiBackend b;
  const auto s0 = b.setup(default_setup());
  EXPECT_NEAR(polygon_area(s0) * 1e-3, s0.magnet_volume(), 1e-15);
  EXPECT_GT(polygon_area(s0), 0.0);
  EXPECT_FALSE(s0.has_die_load());
  wire::Progress progress;
  v1::FemAdvance a;
  a.set_increment(1);
  const auto s1 = b.advance(a, progress);
  EXPECT_EQ(s1.coords_size(), s0.coords_size());
  EXPECT_NEAR(s1.reduction(), 0.02, 1e-12);
  EXPECT_NEAR(s1.time(), 0.02 * s0.upper_die() / 1e-3, 1e-9);
  EXPECT_NEAR(s1.magnet_volume() / s0.magnet_volume(), 1.0, 1e-9);
  EXPECT_GT(s1.die_load(), 0.0);
  EXPECT_GT(s1.magnet_pressure(), 0.0);
  EXPECT_GT(s1.mesh_quality(), 0.5);
  EXPECT_NEAR(s1.upper_die(), s0.upper_die() * 0.98, 1e-12);

  const auto saved = b.save();
  a.set_increment(2);
  const auto s2 = b.advance(a, progress);
  b.restore(*saved);
  const auto s2b = b.advance(a, progress);
  EXPECT_DOUBLE_EQ(s2.die_load(), s2b.die_load());
  EXPECT_DOUBLE_EQ(s2.coords(7), s2b.coords(7));
}

// Two reductions (issue 13, defect 5): InterfaceState.reduction is the workpiece's, the die
// stroke over the capsule's initial height; magnet_reduction is the magnet's own. The capsule's
// lids take part of the stroke, so the magnet loses less height than the dies travel, and more
// than nothing.
TEST(DealiiBackend, ReportsTheMagnetsReductionBesideTheCapsules) {
  const DefaultThreadsAfterwards restore;
  FemService service(std::make_unique<DealiiBackend>());
  wire::Progress progress;
  v1::Envelope setup;
  *setup.mutable_fem_setup() = default_setup();
  const v1::InterfaceState s0 = service.handle(setup, progress).setup_reply().interface();
  ASSERT_TRUE(s0.has_magnet_reduction());
  EXPECT_NEAR(s0.magnet_reduction(), 0.0, 1e-12);  // the cavity is the magnet, 10 mm high
  const double capsule_height = s0.upper_die() - s0.lower_die();
  EXPECT_GT(capsule_height, 10e-3);
  for (std::uint32_t k = 1; k <= 5; ++k) {
    v1::Envelope advance;
    advance.mutable_fem_advance()->set_increment(k);
    const v1::InterfaceState s = service.handle(advance, progress).interface_state();
    const double stroke = s.reduction() * capsule_height;
    const double magnet_loss = s.magnet_reduction() * 10e-3;
    EXPECT_GT(magnet_loss, 0.3 * stroke) << "increment " << k;
    EXPECT_LT(magnet_loss, stroke) << "increment " << k;
    EXPECT_NEAR(s.magnet_volume() / s0.magnet_volume(), 1.0, 1e-9);
  }
}

TEST(DealiiBackend, AxisymmetricReportsTheVolumeOfRevolution) {
  const DefaultThreadsAfterwards restore;
  auto setup = default_setup();
  setup.mutable_geometry()->set_dimension(v1::DIMENSION_AXISYMMETRIC);
  DealiiBackend b;
  const auto s0 = b.setup(setup);
  EXPECT_NEAR(s0.magnet_volume(), M_PI * 25e-6 * 10e-3, 1e-15);
  // Protocol version 2: the modelled half as the meridian profile, not mirrored.
  EXPECT_TRUE(s0.meridian());
  EXPECT_NO_THROW(wire::check_interface_kind(s0, true, "dealii"));
  const int m = s0.coords_size() / 2;
  EXPECT_EQ(s0.segments_size(), 2 * (m - 1));
  EXPECT_EQ(static_cast<std::size_t>(m), b.solver().interface_polygon().size());
  EXPECT_EQ(b.solver().interface_segments(), static_cast<std::size_t>(m - 1));
  double r_max = 0.0;
  for (int k = 0; k < m; ++k) r_max = std::max(r_max, s0.coords(2 * k));
  EXPECT_NEAR(r_max, 5e-3, 1e-15);
  // One pressure per meridian segment, applied as given: equal values are a uniform pressure.
  wire::Progress progress;
  DealiiBackend uniform, segments;
  uniform.setup(setup);
  segments.setup(setup);
  v1::FemAdvance a, c;
  a.set_increment(1);
  a.set_prescribed_pressure(20e6);
  c.set_increment(1);
  for (int k = 0; k + 1 < m; ++k) c.add_segment_pressure(20e6);
  const auto su = uniform.advance(a, progress);
  const auto ss = segments.advance(c, progress);
  EXPECT_TRUE(ss.meridian());
  EXPECT_EQ(ss.magnet_pressure(), 20e6);
  for (int i = 0; i < ss.coords_size(); ++i) EXPECT_NEAR(ss.coords(i), su.coords(i), 1e-13);
  c.set_increment(2);
  c.add_segment_pressure(20e6);  // one per node is one too many
  EXPECT_THROW(segments.advance(c, progress), std::invalid_argument);
}

TEST(DealiiBackend, BadSetupsAreRejectedWithTheKey) {
  const DefaultThreadsAfterwards restore;
  const auto rejects = [](auto edit, const std::string& key) {
    auto s = default_setup();
    edit(s);
    DealiiBackend b;
    try {
      b.setup(s);
      ADD_FAILURE() << "accepted bad " << key;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  rejects(
      [](v1::FemSetup& s) {
        s.mutable_dealii()->set_capsule_width(8e-3);
        s.mutable_dealii()->set_capsule_height(14e-3);
      },
      "fem.capsule_width");
  rejects([](v1::FemSetup& s) { s.mutable_dealii()->set_capsule_volume_rate(1.2); },
          "fem.capsule_volume_rate");
  rejects([](v1::FemSetup& s) { s.mutable_dealii()->set_capsule_volume_rate(0.0); },
          "fem.capsule_volume_rate");
  rejects([](v1::FemSetup& s) { s.mutable_dealii()->set_die_angle(0.4); }, "fem.die_angle");
  rejects([](v1::FemSetup& s) { s.mutable_dealii()->set_flow_stress_constant(-1); },
          "fem.flow_stress_constant");
  rejects(
      [](v1::FemSetup& s) {
        s.mutable_dealii()->set_friction_law(static_cast<v1::FrictionLaw>(7));
      },
      "fem.friction_law");
  rejects([](v1::FemSetup& s) { s.mutable_geometry()->set_dimension(v1::DIMENSION_UNSPECIFIED); },
          "geometry.dimension");
}

// The backend runs deal.II on one thread by default (bit-identical re-runs on any machine).
TEST(DealiiBackend, RunsOnOneThreadByDefault) {
  const DefaultThreadsAfterwards restore;
  { DealiiBackend b; }
  EXPECT_EQ(capsule::thread_count(), 1u);
}

// FemAdvance.segment_pressure: equal values reproduce prescribed_pressure, InterfaceState reports
// their weighted mean; a wrong count and both fields at once are refused without advancing.
TEST(DealiiBackend, SegmentPressuresDriveTheCavityAndAreChecked) {
  const DefaultThreadsAfterwards restore;
  wire::Progress progress;
  DealiiBackend held, uniform, segments;
  held.setup(default_setup());
  uniform.setup(default_setup());
  const auto s0 = segments.setup(default_setup());
  const int n = s0.segments_size() / 2;
  ASSERT_EQ(n, s0.coords_size() / 2);
  v1::FemAdvance a;
  a.set_increment(1);
  const double pressure = held.advance(a, progress).magnet_pressure();
  a.set_prescribed_pressure(pressure);
  const auto su = uniform.advance(a, progress);
  v1::FemAdvance b;
  b.set_increment(1);
  for (int i = 0; i < n; ++i) b.add_segment_pressure(pressure);
  const auto ss = segments.advance(b, progress);
  EXPECT_NEAR(ss.die_load() / su.die_load(), 1.0, 1e-10);
  EXPECT_EQ(ss.magnet_pressure(), pressure);
  for (int i = 0; i < ss.coords_size(); ++i) EXPECT_NEAR(ss.coords(i), su.coords(i), 1e-13);

  // A graded pressure reports its length-weighted mean (plane strain: the thickness cancels).
  v1::FemAdvance c;
  c.set_increment(2);
  double sum = 0.0, length = 0.0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    const double p = pressure * (1.0 + 0.5 * std::abs(ss.coords(2 * i)) / 5e-3);
    const double len = std::hypot(ss.coords(2 * j) - ss.coords(2 * i),
                                  ss.coords(2 * j + 1) - ss.coords(2 * i + 1));
    c.add_segment_pressure(p);
    sum += p * len;
    length += len;
  }
  const auto s2 = segments.advance(c, progress);
  EXPECT_NEAR(s2.magnet_pressure() / (sum / length), 1.0, 1e-12);

  const auto refuses = [&](const v1::FemAdvance& bad, std::vector<std::string> words) {
    try {
      segments.advance(bad, progress);
      ADD_FAILURE() << "accepted a bad FemAdvance";
    } catch (const std::invalid_argument& e) {
      for (const auto& w : words)
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what();
    }
  };
  v1::FemAdvance both = c;
  both.set_increment(3);
  both.set_prescribed_pressure(pressure);
  refuses(both, {"prescribed_pressure", "segment_pressure"});
  v1::FemAdvance short_by_one = c;
  short_by_one.set_increment(3);
  short_by_one.mutable_segment_pressure()->RemoveLast();
  refuses(short_by_one, {std::to_string(n - 1) + " values", std::to_string(n) + " segments"});
  EXPECT_NEAR(segments.solver().reduction(), 0.04, 1e-12);  // neither advanced
}

}  // namespace
}  // namespace mushy::fem
