// Each service alone, as its own process, driven by a test client over the real contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include "proto/wire/child_process.h"
#include "proto/wire/client.h"
#include "proto/wire/errors.h"
#include "proto/wire/protocol.h"
#include "proto/wire/run_keys.h"
#include "run_command.h"
#include "service_process.h"

namespace mushy::e2e {
namespace {

// The real executable as a child process, its scratch log per executable.
struct Service : ServiceProcess {
  Service(const std::string& exe, const std::string& name,
          const std::filesystem::path& state_dir = {})
      : ServiceProcess(exe, name, "harness_" + exe + "_" + test_name(), state_dir) {}
  // ctest runs these tests at once, each in its own process: one scratch log folder per test.
  static std::string test_name() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return info ? info->name() : "none";
  }
};

v1::FemSetup fem_setup(double barrelling = 0.0) {
  v1::FemSetup s;
  s.set_backend("kinematic");
  auto* g = s.mutable_geometry();
  g->set_dimension(v1::DIMENSION_PLANE_STRAIN);
  g->set_magnet_width(4e-3);
  g->set_magnet_height(2e-3);
  g->set_thickness(1e-3);
  s.mutable_stroke()->set_final_reduction(0.5);
  s.mutable_stroke()->set_die_speed(1e-3);
  s.mutable_stroke()->set_increments(10);
  s.mutable_kinematic()->set_barrelling(barrelling);
  s.mutable_kinematic()->set_nodes_per_side(8);
  return s;
}

double area(const v1::InterfaceState& s) {
  double a = 0.0;
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a += s.coords(2 * i) * s.coords(2 * j + 1) - s.coords(2 * j) * s.coords(2 * i + 1);
  }
  return 0.5 * a;
}

// One-way, the backend moves every interface node by homogeneous upsetting: a node first at
// (X, Y) is at (X q, Y / q), q = h0 / h, and the cavity keeps its area [2.7's volume
// constraint]. Two-way, it is a viscous capsule: under a cavity pressure p the volume ratio
// grows by Δt (p − p_hold) / μ per increment, the nodes' x stretched by it.
TEST(FemServiceHarness, KinematicBackendKeepsTheCavityVolumeAndFollowsTheDie) {
  Service fem("fem_kinematic", "fem_service");
  const v1::HelloReply hello = fem.client.hello(v1::ROLE_FEM);
  EXPECT_EQ(hello.backend(), "kinematic");
  v1::Envelope setup;
  *setup.mutable_fem_setup() = fem_setup();
  const double hold = 3e7, viscosity = 1e9;
  setup.mutable_fem_setup()->mutable_kinematic()->set_hold_pressure(hold);
  setup.mutable_fem_setup()->mutable_kinematic()->set_capsule_viscosity(viscosity);
  const v1::InterfaceState s0 = fem.ask(setup).setup_reply().interface();
  EXPECT_EQ(s0.coords_size(), 2 * 4 * 8);
  EXPECT_NEAR(area(s0), 8e-6, 1e-18);
  for (std::uint32_t k = 1; k <= 5; ++k) {
    v1::Envelope adv;
    adv.mutable_fem_advance()->set_increment(k);
    const v1::InterfaceState s = fem.ask(adv).interface_state();
    EXPECT_NEAR(s.reduction(), 0.05 * k, 1e-12);
    EXPECT_NEAR(area(s) / area(s0), 1.0, 1e-12);                    // constant volume
    EXPECT_NEAR(s.upper_die(), 2e-3 * (1 - s.reduction()), 1e-15);  // h = h0 (1 − r)
    EXPECT_NEAR(s.time(), s.reduction() * 2e-3 / 1e-3, 1e-12);      // constant die speed
    EXPECT_NEAR(s.magnet_volume(), area(s) * 1e-3, 1e-20);
    const double q = 1.0 / (1.0 - s.reduction());
    ASSERT_EQ(s.coords_size(), s0.coords_size());
    for (int i = 0; i < s.coords_size(); i += 2) {
      EXPECT_NEAR(s.coords(i), s0.coords(i) * q, 1e-15) << "node " << i / 2 << ", increment " << k;
      EXPECT_NEAR(s.coords(i + 1), s0.coords(i + 1) / q, 1e-15) << "node " << i / 2;
    }
  }
  // Increments 6 to 10 under prescribed cavity pressures above and below the hold pressure.
  const double dt = 0.05 * 2e-3 / 1e-3;  // s per increment
  double J = 1.0;
  for (std::uint32_t k = 6; k <= 10; ++k) {
    const double p = hold + (k % 2 == 0 ? 4e6 : -1.5e6) * k;
    v1::Envelope adv;
    adv.mutable_fem_advance()->set_increment(k);
    adv.mutable_fem_advance()->set_prescribed_pressure(p);
    const v1::InterfaceState s = fem.ask(adv).interface_state();
    J += dt * (p - hold) / viscosity;
    EXPECT_NEAR(area(s) / area(s0), J, 1e-12) << "increment " << k;
    EXPECT_NEAR(s.magnet_volume(), area(s) * 1e-3, 1e-20);
    const double q = 1.0 / (1.0 - s.reduction());
    for (int i = 0; i < s.coords_size(); i += 2)
      EXPECT_NEAR(s.coords(i), s0.coords(i) * q * J, 1e-15) << "node " << i / 2;
  }
  EXPECT_GT(J, 1.0 + 1e-3);  // the pressures moved the volume measurably
}

TEST(FemServiceHarness, OrderIsEnforcedAndStateRestores) {
  Service fem("fem_kinematic", "fem_service");
  fem.client.hello(v1::ROLE_FEM);
  v1::Envelope adv;
  adv.mutable_fem_advance()->set_increment(1);
  EXPECT_THROW(fem.ask(adv), wire::RemoteError);  // before setup
  v1::Envelope setup;
  *setup.mutable_fem_setup() = fem_setup(0.5);
  fem.ask(setup);
  v1::Envelope skip;
  skip.mutable_fem_advance()->set_increment(2);
  try {
    fem.ask(skip);
    FAIL() << "an increment out of order was served";
  } catch (const wire::RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST);
    EXPECT_NE(e.remote_message().find("expected 1"), std::string::npos) << e.what();
  }
  fem.ask(adv);
  v1::Envelope save;
  save.mutable_save_state()->set_tag("k1");
  fem.ask(save);
  v1::Envelope adv2;
  adv2.mutable_fem_advance()->set_increment(2);
  const v1::InterfaceState first = fem.ask(adv2).interface_state();
  v1::Envelope restore;
  restore.mutable_restore_state()->set_tag("k1");
  EXPECT_EQ(fem.ask(restore).state_ack().increment(), 1u);
  const v1::InterfaceState again = fem.ask(adv2).interface_state();
  EXPECT_EQ(first.SerializeAsString(), again.SerializeAsString());
}

v1::DemSetup dem_setup() {
  v1::DemSetup s;
  s.set_seed(11);
  s.set_dimension(v1::DIMENSION_PLANE_STRAIN);
  auto* g = s.mutable_grains();
  g->set_shape(v1::GRAIN_SHAPE_ELLIPSE);
  g->set_count(30);
  g->set_solid_fraction(0.6);
  g->set_aspect_ratio(2.0);
  g->set_density(7860.0);
  g->set_thickness(1e-3);
  auto* c = s.mutable_contact();
  c->set_method(v1::CONTACT_METHOD_COMMON_NORMAL);
  c->set_normal_law(v1::CONTACT_NORMAL_LAW_THESIS_HALF_SPRING);
  c->set_tangential_law(v1::CONTACT_TANGENTIAL_LAW_COULOMB_SPRING);
  c->set_normal_stiffness(6.5e10);
  c->set_tangential_stiffness(1.5e10);
  c->set_friction(0.1);
  c->set_wall_friction(0.1);
  c->set_normal_damping_ratio(0.3);
  c->set_tangential_damping_ratio(0.3);
  c->set_max_iterations(50);
  c->set_tolerance(1e-10);
  auto* l = s.mutable_liquid();
  l->set_model(v1::LIQUID_MODEL_DRAG);
  l->set_density(6900.0);
  l->set_viscosity(8e-3);
  l->set_reynolds_limit(1.0);
  l->set_free_surface(v1::FREE_SURFACE_FLOOD_FILL);
  l->set_flow(v1::LIQUID_FLOW_CAVITY);
  auto* t = s.mutable_time();
  t->set_safety(0.3);
  t->set_mass_scaling(1e8);
  t->set_time_scaling(1.0);
  t->set_neighbour_skin(0.5);
  t->set_max_overlap(0.5);
  auto* p = s.mutable_packing();
  p->set_method(v1::PACKING_METHOD_GROW_RELAX);
  p->set_max_steps(200000);
  p->set_force_tolerance(1e-3);
  p->set_initial_scale(0.5);
  p->set_growth_stages(5);
  s.mutable_metrics()->set_grid_nx(2);
  s.mutable_metrics()->set_grid_ny(2);
  s.mutable_metrics()->set_crop_samples(100);
  return s;
}

v1::InterfaceState square(double side, double reduction, std::uint32_t increment) {
  v1::InterfaceState s;
  s.set_increment(increment);
  s.set_reduction(reduction);
  s.set_time(reduction * side / 20e-3);  // 20 mm/s
  const double h = side * (1 - reduction), w = side * side / h;
  for (double v : {-w / 2, 0.0, w / 2, 0.0, w / 2, h, -w / 2, h}) s.add_coords(v);
  return s;
}

TEST(DemServiceHarness, PacksAdvancesAndRedoesAnIncrementIdentically) {
  Service dem("dem_service", "dem_service");
  EXPECT_EQ(dem.client.hello(v1::ROLE_DEM).backend(), "grains-2d-3d");
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  const v1::SetupReply reply = dem.ask(setup).setup_reply();
  EXPECT_TRUE(reply.packing().converged());
  EXPECT_NEAR(reply.packing().solid_fraction(), 0.6, 1e-9);
  EXPECT_EQ(reply.frame().count(), 30u);
  EXPECT_LE(reply.packing().time_step(), reply.packing().critical_time_step());

  v1::Envelope a1;
  a1.mutable_dem_advance()->set_increment(1);
  *a1.mutable_dem_advance()->mutable_target() = square(2e-3, 0.05, 1);
  const v1::DemReport r1 = dem.ask(a1).dem_report();
  EXPECT_EQ(r1.increment(), 1u);
  EXPECT_GT(r1.steps(), 0u);
  EXPECT_NEAR(r1.solid_fraction(), 0.6, 1e-9);  // the cavity keeps its area

  v1::Envelope save;
  save.mutable_save_state()->set_tag("start of 2");
  dem.ask(save);
  v1::Envelope a2;
  a2.mutable_dem_advance()->set_increment(2);
  *a2.mutable_dem_advance()->mutable_target() = square(2e-3, 0.10, 2);
  a2.mutable_dem_advance()->set_want_frame(true);
  const v1::DemReport first = dem.ask(a2).dem_report();
  v1::Envelope restore;
  restore.mutable_restore_state()->set_tag("start of 2");
  EXPECT_EQ(dem.ask(restore).state_ack().increment(), 1u);
  const v1::DemReport again = dem.ask(a2).dem_report();
  EXPECT_EQ(first.frame().SerializeAsString(), again.frame().SerializeAsString());
  EXPECT_EQ(first.alignment(), again.alignment());
}

// The cavity liquid's bulk response: a cavity that keeps its area gives no liquid pressure; one
// that loses 1 % of its area gives K (1 - V/V0) with V = area x (1 - phi) x thickness, and the
// reported interface pressure is the sum of the contact and liquid parts.
TEST(DemServiceHarness, CavityLiquidPressureFollowsItsVolume) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  const double k = 2e9, side = 2e-3, t = 1e-3;
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  setup.mutable_dem_setup()->mutable_liquid()->set_cavity_bulk_modulus(k);
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(side, 0.0, 0);
  const v1::SetupReply reply = dem.ask(setup).setup_reply();
  const double phi0 = reply.packing().solid_fraction();
  const double v0 = side * side * (1 - phi0) * t;

  v1::Envelope a1;
  a1.mutable_dem_advance()->set_increment(1);
  *a1.mutable_dem_advance()->mutable_target() = square(side, 0.05, 1);
  const v1::DemReport r1 = dem.ask(a1).dem_report();
  ASSERT_TRUE(r1.has_liquid_pressure());
  EXPECT_NEAR(r1.liquid_volume() / v0, 1.0, 1e-9);
  EXPECT_NEAR(r1.liquid_pressure(), 0.0, 1e-9 * k);
  EXPECT_DOUBLE_EQ(r1.mean_interface_pressure(), r1.contact_pressure() + r1.liquid_pressure());

  // Shrink the cavity by 1 % of its area (the grains keep theirs).
  v1::InterfaceState smaller = square(side, 0.10, 2);
  for (int i = 0; i < smaller.coords_size(); ++i)
    smaller.set_coords(i, smaller.coords(i) * std::sqrt(0.99));
  v1::Envelope a2;
  a2.mutable_dem_advance()->set_increment(2);
  *a2.mutable_dem_advance()->mutable_target() = smaller;
  const v1::DemReport r2 = dem.ask(a2).dem_report();
  const double v = area(smaller) * (1 - r2.solid_fraction()) * t;
  EXPECT_NEAR(r2.liquid_volume() / v, 1.0, 1e-9);
  EXPECT_NEAR(r2.liquid_pressure(), k * (1 - v / v0), 1e-6 * k);
  EXPECT_GT(r2.liquid_pressure(), 0.0);  // compression positive
  EXPECT_DOUBLE_EQ(r2.mean_interface_pressure(), r2.contact_pressure() + r2.liquid_pressure());
}

// A square of `side` squeezed by `reduction` at constant area, `per_side` nodes on each side,
// then scaled in area by `area_factor` (a cavity that loses liquid).
v1::InterfaceState squeezed(double side, double reduction, std::uint32_t increment, int per_side,
                            double area_factor = 1.0) {
  v1::InterfaceState s;
  s.set_increment(increment);
  s.set_reduction(reduction);
  s.set_time(reduction * side / 20e-3);
  const double h = side * (1 - reduction), w = side * side / h, f = std::sqrt(area_factor);
  const double corners[5][2] = {{-w / 2, 0}, {w / 2, 0}, {w / 2, h}, {-w / 2, h}, {-w / 2, 0}};
  for (int c = 0; c < 4; ++c)
    for (int k = 0; k < per_side; ++k) {
      const double t = static_cast<double>(k) / per_side;
      s.add_coords(f * (corners[c][0] + t * (corners[c + 1][0] - corners[c][0])));
      s.add_coords(f * (corners[c][1] + t * (corners[c + 1][1] - corners[c][1])));
    }
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    s.add_segments(static_cast<std::uint32_t>(i));
    s.add_segments(static_cast<std::uint32_t>((i + 1) % n));
  }
  return s;
}

v1::InterfaceState increment_target(std::uint32_t k) {
  return squeezed(2e-3, 0.05 * k, k, 3, std::pow(0.997, k));
}

v1::DemSetup dem_setup_with_liquid() {
  v1::DemSetup s = dem_setup();
  s.mutable_liquid()->set_cavity_bulk_modulus(2e9);
  *s.mutable_initial_interface() = squeezed(2e-3, 0.0, 0, 3);
  return s;
}

v1::Envelope advance_to(std::uint32_t k) {
  v1::Envelope a;
  a.mutable_dem_advance()->set_increment(k);
  *a.mutable_dem_advance()->mutable_target() = increment_target(k);
  a.mutable_dem_advance()->set_want_frame(true);
  return a;
}

// A report without its wall-clock timings: what must repeat exactly.
std::string repeatable(v1::DemReport r) {
  r.clear_timings();
  return r.SerializeAsString();
}

// Kill after increment k, resume from the state file: the same run.
TEST(DemServiceHarness, ResumesFromAStateFileIdentically) {
  const auto states = scratch("dem_state_file");
  const std::string path = "k2.state";  // a name in the service's state folder
  std::vector<v1::DemReport> uninterrupted;
  v1::Frame frame2;
  {
    Service dem("dem_service", "dem_service", states);
    dem.client.hello(v1::ROLE_DEM);
    v1::Envelope setup;
    *setup.mutable_dem_setup() = dem_setup_with_liquid();
    dem.ask(setup);
    for (std::uint32_t k = 1; k <= 2; ++k) frame2 = dem.ask(advance_to(k)).dem_report().frame();
    v1::Envelope save;
    save.mutable_save_state()->set_tag("k2");
    save.mutable_save_state()->set_file(path);
    EXPECT_EQ(dem.ask(save).state_ack().increment(), 2u);
    EXPECT_TRUE(std::filesystem::is_regular_file(states / path));
    for (std::uint32_t k = 3; k <= 4; ++k)
      uninterrupted.push_back(dem.ask(advance_to(k)).dem_report());

    // The same service goes back to the file (and then knows it by its tag too).
    v1::Envelope restore;
    restore.mutable_restore_state()->set_tag("from file");
    restore.mutable_restore_state()->set_file(path);
    EXPECT_EQ(dem.ask(restore).state_ack().increment(), 2u);
    EXPECT_EQ(repeatable(dem.ask(advance_to(3)).dem_report()), repeatable(uninterrupted[0]));
    restore.mutable_restore_state()->clear_file();
    EXPECT_EQ(dem.ask(restore).state_ack().increment(), 2u);
    EXPECT_EQ(repeatable(dem.ask(advance_to(3)).dem_report()), repeatable(uninterrupted[0]));
  }
  ASSERT_EQ(uninterrupted.size(), 2u);
  EXPECT_GT(uninterrupted[1].liquid_pressure(), 0.0);  // the service's own state matters
  EXPECT_GT(uninterrupted[1].contact_pressure(), 0.0);

  Service dem("dem_service", "dem_service", states);
  const v1::HelloReply hello = dem.client.hello(v1::ROLE_DEM);
  EXPECT_NE(std::find(hello.capabilities().begin(), hello.capabilities().end(), "state-file"),
            hello.capabilities().end());
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup_with_liquid();
  setup.mutable_dem_setup()->set_state_file(path);
  const v1::SetupReply reply = dem.ask(setup).setup_reply();
  EXPECT_EQ(reply.packing().steps(), 0u);  // nothing packed
  EXPECT_EQ(reply.interface().SerializeAsString(), increment_target(2).SerializeAsString());
  EXPECT_EQ(reply.frame().SerializeAsString(), frame2.SerializeAsString());
  for (std::uint32_t k = 3; k <= 4; ++k) {
    const v1::DemReport r = dem.ask(advance_to(k)).dem_report();
    EXPECT_EQ(repeatable(r), repeatable(uninterrupted[k - 3])) << "increment " << k;
    EXPECT_EQ(r.mean_interface_pressure(), uninterrupted[k - 3].mean_interface_pressure());
    EXPECT_EQ(r.frame().SerializeAsString(), uninterrupted[k - 3].frame().SerializeAsString());
  }
}

TEST(DemServiceHarness, MissingOrBadStateFilesAreRefusedWithThePath) {
  const auto dir = scratch("dem_bad_state_file");
  const std::string missing = "missing.state";
  const std::string bad = "bad.state";
  {
    std::FILE* f = std::fopen((dir / bad).c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("not a checkpoint", f);
    std::fclose(f);
  }
  auto expect_error = [](Service& dem, const v1::Envelope& e, v1::ErrorCode code,
                         const std::string& path) {
    try {
      dem.ask(e);
      ADD_FAILURE() << "accepted " << path;
    } catch (const wire::RemoteError& x) {
      EXPECT_EQ(x.code(), code) << x.what();
      EXPECT_NE(x.remote_message().find(path), std::string::npos) << x.what();
    }
  };
  {
    Service dem("dem_service", "dem_service", dir);
    dem.client.hello(v1::ROLE_DEM);
    v1::Envelope setup;
    *setup.mutable_dem_setup() = dem_setup();
    setup.mutable_dem_setup()->set_state_file(missing);
    expect_error(dem, setup, v1::ERROR_CODE_INVALID_SETUP, missing);
    setup.mutable_dem_setup()->set_state_file(bad);
    expect_error(dem, setup, v1::ERROR_CODE_INVALID_SETUP, bad);
  }
  Service dem("dem_service", "dem_service", dir);
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  v1::Envelope restore;
  restore.mutable_restore_state()->set_tag("t");
  restore.mutable_restore_state()->set_file(missing);
  expect_error(dem, restore, v1::ERROR_CODE_UNKNOWN_STATE, missing);
  restore.mutable_restore_state()->set_file(bad);
  expect_error(dem, restore, v1::ERROR_CODE_BAD_REQUEST, bad);
  v1::Envelope save;
  save.mutable_save_state()->set_tag("t");
  save.mutable_save_state()->set_file("no-such-dir/x.state");
  expect_error(dem, save, v1::ERROR_CODE_BAD_REQUEST, "no-such-dir/x.state");
}

// Issue 17: mutated SaveState paths made the DEM write files at /t, /tm and elsewhere outside
// its run. A state file is now a name in the service's state folder: an absolute path, a '..'
// or an odd character is refused naming what is allowed, nothing is written, the service lives;
// and a service started without a state folder takes no file at all.
TEST(DemServiceHarness, StateFilesOnlyInsideTheStateFolder) {
  const auto root = scratch("dem_state_folder");
  const auto states = root / "run";
  std::filesystem::create_directories(states);
  Service dem("dem_service", "dem_service", states);
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  const std::vector<std::string> refused = {(root / "outside.state").string(),
                                            "../outside.state",
                                            "a/../../outside.state",
                                            "./x",
                                            "a//b",
                                            "x\n",
                                            std::string("x\0y", 3),
                                            "sp ace",
                                            std::string(256, 'a'),
                                            "/t"};
  for (const std::string& name : refused) {
    v1::Envelope save;
    save.mutable_save_state()->set_tag("t");
    save.mutable_save_state()->set_file(name);
    try {
      dem.ask(save);
      ADD_FAILURE() << "saved to '" << name << "'";
    } catch (const wire::RemoteError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST) << e.what();
      EXPECT_NE(e.remote_message().find("save_state.file"), std::string::npos) << e.what();
      EXPECT_NE(e.remote_message().find("refused"), std::string::npos) << e.what();
    }
  }
  std::size_t files = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(root))
    files += f.is_regular_file();
  EXPECT_EQ(files, 0u) << "a refused name wrote a file";
  // Inside the folder, a sub-folder name is fine.
  std::filesystem::create_directories(states / "sub");
  v1::Envelope save;
  save.mutable_save_state()->set_tag("t");
  save.mutable_save_state()->set_file("sub/k0.state");
  EXPECT_EQ(dem.ask(save).state_ack().increment(), 0u);
  EXPECT_TRUE(std::filesystem::is_regular_file(states / "sub" / "k0.state"));
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);

  Service bare("dem_service", "dem_service");  // no --state-dir
  bare.client.hello(v1::ROLE_DEM);
  bare.ask(setup);
  save.mutable_save_state()->set_file("k0.state");
  try {
    bare.ask(save);
    ADD_FAILURE() << "a service without a state folder wrote a file";
  } catch (const wire::RemoteError& e) {
    EXPECT_NE(e.remote_message().find("without --state-dir"), std::string::npos) << e.what();
  }
  save.mutable_save_state()->clear_file();
  EXPECT_EQ(bare.ask(save).state_ack().increment(), 0u);  // in memory still works
}

// The per-segment pressures of a real run average, weighted by segment length, to the mean
// interface pressure (contact and liquid parts alike).
TEST(DemServiceHarness, SegmentPressuresAverageToTheInterfacePressure) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup_with_liquid();
  dem.ask(setup);
  for (std::uint32_t k = 1; k <= 3; ++k) {
    const v1::DemReport r = dem.ask(advance_to(k)).dem_report();
    const v1::InterfaceState s = increment_target(k);
    const int n = s.coords_size() / 2;
    ASSERT_EQ(r.segment_pressure_size(), n);
    double weighted = 0.0, length = 0.0, lo = r.segment_pressure(0), hi = lo;
    for (int e = 0; e < n; ++e) {
      const int f = (e + 1) % n;
      const double l =
          std::hypot(s.coords(2 * f) - s.coords(2 * e), s.coords(2 * f + 1) - s.coords(2 * e + 1));
      weighted += r.segment_pressure(e) * l;
      length += l;
      lo = std::min(lo, r.segment_pressure(e));
      hi = std::max(hi, r.segment_pressure(e));
      EXPECT_GE(r.segment_pressure(e), r.liquid_pressure());  // contact forces push, never pull
    }
    EXPECT_GT(r.mean_interface_pressure(), r.liquid_pressure());
    EXPECT_NEAR(weighted / length, r.mean_interface_pressure(),
                1e-12 * std::abs(r.mean_interface_pressure()))
        << "increment " << k;
    EXPECT_GT(hi, lo);  // the grains do not press evenly
    const std::string at = "increment_" + std::to_string(k);
    auto sci = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.6e", v);
      return std::string(b);
    };
    RecordProperty(at + "_mean_interface_pressure", sci(r.mean_interface_pressure()));
    RecordProperty(at + "_liquid_pressure", sci(r.liquid_pressure()));
    RecordProperty(at + "_segment_pressure_min", sci(lo));
    RecordProperty(at + "_segment_pressure_max", sci(hi));
    RecordProperty(at + "_weighted_mean_relative_error",
                   sci(weighted / length / r.mean_interface_pressure() - 1.0));
  }
}

// Issue 17: packing.growth_stages = 4294967295 killed the service (SIGFPE: stages + 1 wrapped to
// 0 in a division). It is refused where it enters, naming the key and its range, and the service
// stays alive: a sound setup afterwards packs.
TEST(DemServiceHarness, OutOfRangeGrowthStagesAreRefusedAndTheServiceLives) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  setup.mutable_dem_setup()->mutable_packing()->set_growth_stages(4294967295u);
  try {
    dem.ask(setup);
    FAIL() << "4294967295 growth stages were accepted";
  } catch (const wire::RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_SETUP) << e.what();
    EXPECT_NE(e.remote_message().find("packing.growth_stages = 4294967295: must be in [1, 1000]"),
              std::string::npos)
        << e.what();
  }
  setup.mutable_dem_setup()->mutable_packing()->set_growth_stages(5);
  const v1::SetupReply ok = dem.ask(setup).setup_reply();
  EXPECT_GT(ok.packing().steps(), 0u);
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);
}

// Issue 17: restoring from /dev/zero threw bad_alloc (the read was unbounded); it and a file of
// noise are refused as not a state file, and the service answers on.
TEST(DemServiceHarness, EndlessOrRandomStateFilesAreRefused) {
  const auto dir = scratch("dem_noise_state_file");
  const std::string noise = "noise.state";
  // /dev/zero itself is no name; a link to it inside the state folder is the same read.
  std::filesystem::create_symlink("/dev/zero", dir / "zero.state");
  {
    std::FILE* f = std::fopen((dir / noise).c_str(), "wb");
    ASSERT_NE(f, nullptr);
    for (unsigned x = 12345, i = 0; i < 4096; ++i)
      std::fputc((x = x * 1103515245 + 12345) >> 16, f);
    std::fclose(f);
  }
  Service dem("dem_service", "dem_service", dir);
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  for (const std::string& path : {std::string("zero.state"), noise}) {
    v1::Envelope restore;
    restore.mutable_restore_state()->set_tag("t");
    restore.mutable_restore_state()->set_file(path);
    try {
      dem.ask(restore);
      ADD_FAILURE() << "restored " << path;
    } catch (const wire::RemoteError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST) << e.what();
      EXPECT_NE(e.remote_message().find("/" + path + "': not a mushy DEM state file"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);
}

TEST(DemServiceHarness, InvalidSetupIsRefusedWithTheReason) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  setup.mutable_dem_setup()->mutable_grains()->set_count(0);
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  try {
    dem.ask(setup);
    FAIL() << "zero grains were accepted";
  } catch (const wire::RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_SETUP);
    EXPECT_NE(e.remote_message().find("grains.count"), std::string::npos) << e.what();
  }
  v1::Envelope restore;
  restore.mutable_restore_state()->set_tag("never saved");
  EXPECT_THROW(dem.ask(restore), wire::RemoteError);
}

// Issue 17: the contract is an entry point too. A setup field at inf or NaN was taken
// (aspect_ratio = inf, normal_stiffness = inf, friction = inf, tolerance = NaN); each is
// refused naming its field (the case key), and a good setup is served after them.
TEST(DemServiceHarness, NonFiniteSetupFieldsAreRefusedNamingTheField) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    std::function<void(v1::DemSetup&)> set;
    std::string message;
  };
  const std::vector<Bad> bad{
      {[&](v1::DemSetup& s) { s.mutable_grains()->set_aspect_ratio(inf); },
       "dem_setup: grains.aspect_ratio = inf: must be a finite number"},
      {[&](v1::DemSetup& s) { s.mutable_contact()->set_normal_stiffness(inf); },
       "dem_setup: contact.normal_stiffness = inf: must be a finite number"},
      {[&](v1::DemSetup& s) { s.mutable_contact()->set_friction(inf); },
       "dem_setup: contact.friction = inf: must be a finite number"},
      {[&](v1::DemSetup& s) { s.mutable_contact()->set_tolerance(nan); },
       "dem_setup: contact.tolerance = nan: must be a finite number"},
      {[&](v1::DemSetup& s) { s.mutable_initial_interface()->set_coords(2, -inf); },
       "dem_setup: initial_interface.coords[2] = -inf: must be a finite number"},
  };
  for (const Bad& b : bad) {
    v1::Envelope setup;
    *setup.mutable_dem_setup() = dem_setup();
    *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
    b.set(*setup.mutable_dem_setup());
    try {
      dem.ask(setup);
      ADD_FAILURE() << "accepted: " << b.message;
    } catch (const wire::RemoteError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_SETUP) << e.what();
      EXPECT_NE(e.remote_message().find(b.message), std::string::npos) << e.what();
    }
  }
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  EXPECT_GT(dem.ask(setup).setup_reply().packing().steps(), 0u);
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);
}

// Issue 17: a target time of inf or 1e300 s returned a report of 0 steps, a coordinate at inf
// a pressure of 0. Each is refused naming the field; then the increment is served.
TEST(DemServiceHarness, AdvancesThatCannotBeSteppedAreRefusedNamingTheField) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    std::function<void(v1::InterfaceState&)> set;
    std::string message;
  };
  const std::vector<Bad> bad{
      {[&](v1::InterfaceState& t) { t.set_time(inf); },
       "dem_advance.target.time = inf: must be a finite number"},
      {[&](v1::InterfaceState& t) { t.set_time(1e300); },
       "dem_advance.target.time: the increment of 1e+300 s (DEM clock) needs"},
      {[&](v1::InterfaceState& t) { t.set_time(0.0); },
       "dem_advance.target.time must be after the current time 0 s"},
      {[&](v1::InterfaceState& t) { t.set_coords(3, inf); },
       "dem_advance.target.coords[3] = inf: must be a finite number"},
  };
  for (const Bad& b : bad) {
    v1::Envelope a;
    a.mutable_dem_advance()->set_increment(1);
    *a.mutable_dem_advance()->mutable_target() = square(2e-3, 0.05, 1);
    b.set(*a.mutable_dem_advance()->mutable_target());
    try {
      const v1::DemReport r = dem.ask(a).dem_report();
      ADD_FAILURE() << "served with " << r.steps() << " steps: " << b.message;
    } catch (const wire::RemoteError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST) << e.what();
      EXPECT_NE(e.remote_message().find(b.message), std::string::npos) << e.what();
    }
  }
  v1::Envelope a;
  a.mutable_dem_advance()->set_increment(1);
  *a.mutable_dem_advance()->mutable_target() = square(2e-3, 0.05, 1);
  EXPECT_GT(dem.ask(a).dem_report().steps(), 0u);
}

// Issue 17: an increment of 0 steps ended with the grains 3.79 minor semi-axes into the wall
// and reported it as a good one. The step budget now makes 0 steps impossible; a wall that
// jumps into the grains in one step must still be a NUMERICAL failure naming the limit (the
// engines' per-step check, and behind it the service's end-of-increment check).
TEST(DemServiceHarness, AnIncrementEndingBeyondTheOverlapLimitIsANumericalFailure) {
  Service dem("dem_service", "dem_service");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  v1::Envelope a;
  a.mutable_dem_advance()->set_increment(1);
  v1::InterfaceState target = square(2e-3, 0.3, 1);
  target.set_time(1e-12);  // one step: the wall jumps 30 % into the grains
  *a.mutable_dem_advance()->mutable_target() = target;
  try {
    const v1::DemReport r = dem.ask(a).dem_report();
    ADD_FAILURE() << "served: " << r.steps() << " steps, max overlap " << r.max_overlap();
  } catch (const wire::RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_NUMERICAL) << e.what();
    EXPECT_NE(e.remote_message().find("(limit time.max_overlap = 0.5)"), std::string::npos)
        << e.what();
  }
}

// Issue 17: nodes_per_side >= 2^31 made an interface of 0 nodes; a width at inf was taken.
TEST(FemServiceHarness, OutOfRangeOrNonFiniteSetupIsRefusedNamingTheKey) {
  Service fem("fem_kinematic", "fem_service");
  fem.client.hello(v1::ROLE_FEM);
  struct Bad {
    std::function<void(v1::FemSetup&)> set;
    std::string message;
  };
  const std::vector<Bad> bad{
      {[](v1::FemSetup& s) { s.mutable_kinematic()->set_nodes_per_side(2147483648u); },
       "fem.nodes_per_side = 2147483648: must be in [2, 10000]"},
      {[](v1::FemSetup& s) {
         s.mutable_geometry()->set_magnet_width(std::numeric_limits<double>::infinity());
       },
       "fem_setup: geometry.magnet_width = inf: must be a finite number"},
  };
  for (const Bad& b : bad) {
    v1::Envelope setup;
    *setup.mutable_fem_setup() = fem_setup();
    b.set(*setup.mutable_fem_setup());
    try {
      fem.ask(setup);
      ADD_FAILURE() << "accepted: " << b.message;
    } catch (const wire::RemoteError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_SETUP) << e.what();
      EXPECT_NE(e.remote_message().find(b.message), std::string::npos) << e.what();
    }
  }
  v1::Envelope setup;
  *setup.mutable_fem_setup() = fem_setup();
  EXPECT_GT(fem.ask(setup).setup_reply().interface().coords_size(), 0);
}

}  // namespace
}  // namespace mushy::e2e

namespace mushy::e2e {
namespace {

// Issue 17: a second local client connected to a running DEM got SaveState to a path of its
// choosing and Shutdown acknowledged. Now a service answers only the client holding its run's
// keys: a foreign client (no keys; its own keys; this run's client key but the wrong service
// key) gets no answer to hello, save, restore, advance or shutdown, nothing is written, the
// service logs each refusal and serves its run on, bit for bit as if nobody had knocked.
// GCC 12 with the sanitizers warns, falsely, of an uninitialised string when an optional of
// keys is assigned in the loop below (-Wmaybe-uninitialized, a -Werror stop).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
TEST(DemServiceHarness, AForeignClientCanNeitherSaveRestoreAdvanceNorShutDown) {
  const auto states = scratch("dem_foreign_states");
  // A log folder of its own: ctest runs the other harness tests at the same time, and each
  // starts by emptying its scratch folder.
  ServiceProcess dem("dem_service", "dem_service", "harness_foreign_client", states);
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-3, 0.0, 0);
  dem.ask(setup);
  v1::Envelope a1;
  a1.mutable_dem_advance()->set_increment(1);
  *a1.mutable_dem_advance()->mutable_target() = square(2e-3, 0.05, 1);
  const v1::DemReport r1 = dem.ask(a1).dem_report();

  const wire::RunKeys other = wire::RunKeys::generate();
  std::vector<std::pair<std::string, std::optional<wire::ClientKeys>>> foreigners = {
      {"no keys", std::nullopt},
      {"its own client keys",
       wire::ClientKeys{dem.keys.client.server_public, other.client.client_public,
                        other.client.client_secret}},
      {"the run's client key, another service key",
       wire::ClientKeys{other.client.server_public, dem.keys.client.client_public,
                        dem.keys.client.client_secret}}};
  std::vector<v1::Envelope> requests(5);
  requests[0].mutable_hello()->set_role(v1::ROLE_ORCHESTRATOR);
  requests[1].mutable_save_state()->set_tag("x");
  requests[1].mutable_save_state()->set_file("stolen.state");
  requests[2].mutable_restore_state()->set_tag("x");
  requests[3] = a1;
  requests[3].mutable_dem_advance()->set_increment(2);
  requests[4].mutable_shutdown();
  for (const auto& [who, keys] : foreigners) {
    wire::ClientOptions o;
    o.liveness = std::chrono::milliseconds(700);
    o.retries = 0;
    o.keys = keys;
    for (const v1::Envelope& r : requests) {
      wire::Client foreign("dem_service", dem.child.endpoint(), o);
      EXPECT_THROW(foreign.request(r, wire::Idempotent::kYes), wire::PeerLost)
          << who << ": '" << wire::payload_name(r) << "' was answered";
    }
  }
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);
  EXPECT_TRUE(std::filesystem::is_empty(states)) << "a foreign client made a file";

  // The run goes on where it was: increment 2 as an undisturbed service gives it.
  v1::Envelope a2 = a1;
  a2.mutable_dem_advance()->set_increment(2);
  *a2.mutable_dem_advance()->mutable_target() = square(2e-3, 0.10, 2);
  const v1::DemReport r2 = dem.ask(a2).dem_report();
  std::ifstream in(dem.child.log_file());
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  {
    ServiceProcess quiet("dem_service", "dem_service", "harness_dem_service_quiet");
    quiet.client.hello(v1::ROLE_DEM);
    quiet.ask(setup);
    EXPECT_EQ(repeatable(quiet.ask(a1).dem_report()), repeatable(r1));
    EXPECT_EQ(repeatable(quiet.ask(a2).dem_report()), repeatable(r2));
  }
  std::size_t refusals = 0;
  for (auto at = log.find("refused a connection"); at != std::string::npos;
       at = log.find("refused a connection", at + 1))
    ++refusals;
  EXPECT_GE(refusals, 3u) << log;
  EXPECT_NE(log.find("its client key is not this run's"), std::string::npos) << log;
  EXPECT_NE(log.find("the security handshake failed"), std::string::npos) << log;
}
#pragma GCC diagnostic pop

}  // namespace
}  // namespace mushy::e2e

namespace mushy::e2e {
namespace {

// Issue 17: a busy service ignored everything, Shutdown included, until its request ended (more
// than 20 s for absurd inputs). Now Shutdown interrupts: it is acknowledged at once, the busy
// request's client gets an Error saying why, and the process exits.
TEST(DemServiceHarness, ShutdownInterruptsALongRequest) {
  ServiceProcess dem("dem_service", "dem_service", "harness_long_request");
  dem.client.hello(v1::ROLE_DEM);
  v1::Envelope setup;
  *setup.mutable_dem_setup() = dem_setup();
  *setup.mutable_dem_setup()->mutable_initial_interface() = square(2e-2, 0.0, 0);
  setup.mutable_dem_setup()->mutable_grains()->set_count(20000);  // minutes of packing
  setup.mutable_dem_setup()->mutable_packing()->set_force_tolerance(1e-12);
  setup.mutable_dem_setup()->mutable_packing()->set_max_steps(100000000);
  std::string busy_outcome;
  std::thread busy([&] {
    try {
      dem.client.request(setup, wire::Idempotent::kNo, {});
      busy_outcome = "answered";
    } catch (const wire::RemoteError& e) {
      busy_outcome = e.remote_message();
    } catch (const std::exception& e) {
      busy_outcome = std::string("lost: ") + e.what();
    }
  });
  std::this_thread::sleep_for(std::chrono::seconds(2));  // well into the packing
  EXPECT_EQ(dem.child.exit_reason(), std::nullopt);
  wire::ClientOptions o;
  o.keys = dem.keys.client;
  o.liveness = std::chrono::milliseconds(3000);
  o.retries = 0;
  wire::Client other("dem_service", dem.child.endpoint(), o);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(other.shutdown());
  const auto exited = dem.child.wait(std::chrono::seconds(5));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  busy.join();
  ASSERT_TRUE(exited.has_value()) << "still running 5 s after Shutdown";
  EXPECT_EQ(*exited, "exited with status 0");
  EXPECT_LT(seconds, 3.0);
  RecordProperty("shutdown_to_exit_s", std::to_string(seconds));
  EXPECT_NE(busy_outcome.find("interrupted: the service was told to shut down"), std::string::npos)
      << busy_outcome;
}

}  // namespace
}  // namespace mushy::e2e
