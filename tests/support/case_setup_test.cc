// The translation of a validated case into FemSetup / DemSetup (SI) and the run's settings.
#include "orchestrator/setup/case_setup.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "proto/enum_names.h"
#include "support/case.h"
#include "support/case_schema.h"

namespace mushy::orchestrator {
namespace {

void expect_rel(double got, double want) {
  EXPECT_NEAR(got, want, 1e-12 * std::abs(want));
}

TEST(FemSetup, DefaultsInSi) {
  const v1::FemSetup s = make_fem_setup(Case::from_string("", "f.toml"));
  EXPECT_EQ(s.backend(), "kinematic");
  EXPECT_EQ(s.geometry().dimension(), v1::DIMENSION_PLANE_STRAIN);
  expect_rel(s.geometry().magnet_width(), 0.01);
  expect_rel(s.geometry().magnet_height(), 0.01);
  expect_rel(s.geometry().thickness(), 0.001);
  expect_rel(s.stroke().final_reduction(), 0.5);
  expect_rel(s.stroke().die_speed(), 1e-3);
  EXPECT_EQ(s.stroke().increments(), 50u);
  EXPECT_EQ(s.kinematic().barrelling(), 0.0);
  EXPECT_EQ(s.kinematic().nodes_per_side(), 16u);
}

TEST(FemSetup, CaseValuesConverted) {
  const Case c = Case::from_string(
      "[geometry]\nmagnet_width = \"2 cm\"\nmagnet_height = \"15 mm\"\nthickness = \"500 um\"\n"
      "[stroke]\nfinal_reduction = \"35 %\"\ndie_speed = \"6 mm/min\"\nincrements = 70\n"
      "[fem]\nbarrelling = 0.3\nnodes_per_side = 9\n[output]\nframes_at = [\"0 %\"]\n",
      "f.toml");
  const v1::FemSetup s = make_fem_setup(c);
  expect_rel(s.geometry().magnet_width(), 0.02);
  expect_rel(s.geometry().magnet_height(), 0.015);
  expect_rel(s.geometry().thickness(), 5e-4);
  expect_rel(s.stroke().final_reduction(), 0.35);
  expect_rel(s.stroke().die_speed(), 1e-4);  // 6 mm/min
  EXPECT_EQ(s.stroke().increments(), 70u);
  EXPECT_DOUBLE_EQ(s.kinematic().barrelling(), 0.3);
  EXPECT_EQ(s.kinematic().nodes_per_side(), 9u);
}

// geometry.magnet_aspect_ratio [3.4] reaches the FEM as the resized width and height, at the
// case's stated area (10 mm x 10 mm).
TEST(FemSetup, MagnetAspectRatioSendsTheResizedMagnet) {
  const v1::FemSetup s =
      make_fem_setup(Case::from_string("", "f.toml", {"geometry.magnet_aspect_ratio=3"}));
  expect_rel(s.geometry().magnet_height() / s.geometry().magnet_width(), 3.0);
  expect_rel(s.geometry().magnet_height() * s.geometry().magnet_width(), 1e-4);
}

TEST(DemSetup, ThesisValuesInSi) {
  const v1::DemSetup s = make_dem_setup(Case::from_string("", "d.toml"));
  EXPECT_EQ(s.seed(), 1u);
  EXPECT_EQ(s.dimension(), v1::DIMENSION_PLANE_STRAIN);
  EXPECT_EQ(s.grains().shape(), v1::GRAIN_SHAPE_ELLIPSE);
  EXPECT_EQ(s.grains().count(), 500u);
  expect_rel(s.grains().solid_fraction(), 0.8);
  expect_rel(s.grains().aspect_ratio(), 2.0);
  expect_rel(s.grains().density(), 7860.0);  // 0.00786 g/mm^3
  expect_rel(s.grains().thickness(), 1e-3);
  EXPECT_EQ(s.contact().method(), v1::CONTACT_METHOD_COMMON_NORMAL);
  EXPECT_EQ(s.contact().normal_law(),
            v1::CONTACT_NORMAL_LAW_THESIS);  // the dimension's own: [2.2] here
  EXPECT_EQ(s.contact().tangential_law(), v1::CONTACT_TANGENTIAL_LAW_COULOMB_SPRING);
  expect_rel(s.contact().normal_stiffness(), 6.5e10);      // 65 MN/mm
  expect_rel(s.contact().tangential_stiffness(), 1.5e10);  // 15 MN/mm
  expect_rel(s.contact().friction(), 0.1);
  expect_rel(s.contact().wall_friction(), 0.1);
  expect_rel(s.contact().normal_damping_ratio(), 0.3);
  expect_rel(s.contact().tangential_damping_ratio(), 0.3);
  EXPECT_EQ(s.contact().max_iterations(), 50u);
  expect_rel(s.contact().tolerance(), 1e-10);
  EXPECT_EQ(s.liquid().model(), v1::LIQUID_MODEL_DRAG);
  expect_rel(s.liquid().density(), 6900.0);  // 0.0069 g/mm^3
  expect_rel(s.liquid().viscosity(), 8e-3);  // 8 mPa·s
  expect_rel(s.liquid().reynolds_limit(), 1.0);
  expect_rel(s.time().safety(), 0.5);
  EXPECT_FALSE(s.time().has_time_step());
  expect_rel(s.time().mass_scaling(), 1e8);
  expect_rel(s.time().time_scaling(), 1.0);
  expect_rel(s.time().neighbour_skin(), 0.5);
  expect_rel(s.time().max_overlap(), 0.5);
  EXPECT_EQ(s.packing().method(), v1::PACKING_METHOD_GROW_RELAX);
  EXPECT_EQ(s.packing().max_steps(), 2000000u);
  expect_rel(s.packing().force_tolerance(), 1e-3);
  expect_rel(s.packing().initial_scale(), 0.5);
  EXPECT_EQ(s.packing().growth_stages(), 10u);
  EXPECT_EQ(s.metrics().grid_nx(), 4u);
  EXPECT_EQ(s.metrics().grid_ny(), 4u);
  EXPECT_EQ(s.metrics().crop_samples(), 400u);
  // The orchestrator fills the interface from the FEM's reply.
  EXPECT_FALSE(s.has_initial_interface());
}

TEST(DemSetup, StiffnessScalingSoftensBothSpringsTogether) {
  const Case base = Case::from_string("", "t.toml");
  const Case soft = Case::from_string("", "t.toml", {"contact.stiffness_scaling=0.25"});
  const auto b = make_dem_setup(base).contact();
  const auto s = make_dem_setup(soft).contact();
  EXPECT_DOUBLE_EQ(s.normal_stiffness(), 0.25 * b.normal_stiffness());
  EXPECT_DOUBLE_EQ(s.tangential_stiffness(), 0.25 * b.tangential_stiffness());
  EXPECT_THROW(Case::from_string("", "t.toml", {"contact.stiffness_scaling=0"}), CaseError);
  EXPECT_THROW(Case::from_string("", "t.toml", {"contact.stiffness_scaling=2"}), CaseError);
}

TEST(DemSetup, EnumsAndOptionalsFollowTheCase) {
  const Case c = Case::from_string(
      "[run]\nseed = 12345678901\n[grains]\nshape = \"disc\"\naspect_ratio = 1\n"
      "[contact]\nmethod = \"perram-wertheim\"\n[liquid]\nmodel = \"none\"\n"
      "viscosity = \"0.01 Pa*s\"\n[time]\ntime_step = \"20 ns\"\n[packing]\n"
      "method = \"random-relax\"\n[metrics]\ngrid = [8, 3]\n",
      "d.toml");
  const v1::DemSetup s = make_dem_setup(c);
  EXPECT_EQ(s.seed(), 12345678901u);
  EXPECT_EQ(s.grains().shape(), v1::GRAIN_SHAPE_DISC);
  EXPECT_EQ(s.contact().method(), v1::CONTACT_METHOD_PERRAM_WERTHEIM);
  EXPECT_EQ(s.liquid().model(), v1::LIQUID_MODEL_NONE);
  expect_rel(s.liquid().viscosity(), 0.01);
  ASSERT_TRUE(s.time().has_time_step());
  expect_rel(s.time().time_step(), 2e-8);
  EXPECT_EQ(s.packing().method(), v1::PACKING_METHOD_RANDOM_RELAX);
  EXPECT_EQ(s.metrics().grid_nx(), 8u);
  EXPECT_EQ(s.metrics().grid_ny(), 3u);
}

TEST(SetupEnums, EveryValueTheSchemaAllowsHasATranslation) {
  // The schema's values of a contract enum are its value names (proto/enum_names.h): each one
  // reaches the wire as its enum value, never the unspecified one.
  const v1::DemSetup d = make_dem_setup(Case::from_string("", "d.toml", {"liquid.model=cells"}));
  EXPECT_EQ(d.liquid().model(), v1::LIQUID_MODEL_CELLS);
  const v1::DemSetup v =
      make_dem_setup(Case::from_string("", "d.toml", {"liquid.model=cells-volume"}));
  EXPECT_EQ(v.liquid().model(), v1::LIQUID_MODEL_CELLS_VOLUME);
  EXPECT_EQ(find_key_spec("liquid.model")->allowed,
            (std::vector<std::string>{"none", "drag", "cells", "cells-volume"}));
  EXPECT_EQ(find_key_spec("packing.method")->allowed,
            (std::vector<std::string>{"grow-relax", "random-relax", "hcp-quench"}));
  EXPECT_EQ(contract::key_value(*v1::ContactNormalLaw_descriptor(), 0), std::nullopt);
  EXPECT_EQ(contract::value_of(*v1::ContactNormalLaw_descriptor(), "linear-spring")->number(),
            v1::CONTACT_NORMAL_LAW_LINEAR_SPRING);
  EXPECT_EQ(contract::value_of(*v1::ContactNormalLaw_descriptor(), "unspecified"), nullptr);
  EXPECT_THROW(contract::require_key_value(v1::PACKING_METHOD_UNSPECIFIED, "packing.method"),
               std::invalid_argument);
  for (const auto& v : find_key_spec("run.mode")->allowed)
    EXPECT_NO_THROW(to_coupling_mode(v)) << v;
}

TEST(RunSettings, DefaultsAndDurations) {
  const RunSettings r = make_run_settings(Case::from_string("", "cases/quick-look.toml"));
  EXPECT_EQ(r.name, "quick-look");
  EXPECT_EQ(r.seed, 1u);
  EXPECT_EQ(r.mode, CouplingMode::kOneWay);
  EXPECT_EQ(r.output_dir, "results");
  // output.frames_at empty by default: a frame every 2 % to the final 50 %.
  ASSERT_EQ(r.frames_at.size(), 26u);
  for (size_t k = 0; k < r.frames_at.size(); ++k) EXPECT_NEAR(r.frames_at[k], 0.02 * k, 1e-12);
  const auto short_stroke =
      make_run_settings(Case::from_string("[stroke]\nfinal_reduction = \"5 %\"\n", "f.toml"));
  const std::vector<double> expected{0.0, 0.02, 0.04, 0.05};  // and one at the end
  ASSERT_EQ(short_stroke.frames_at.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(short_stroke.frames_at[k], expected[k], 1e-12);
  EXPECT_TRUE(r.plots);
  EXPECT_TRUE(r.progress);
  EXPECT_EQ(r.transport.liveness, std::chrono::seconds(10));
  EXPECT_EQ(r.transport.heartbeat, std::chrono::milliseconds(500));
  EXPECT_EQ(r.transport.startup_timeout, std::chrono::seconds(20));
  EXPECT_EQ(r.transport.retries, 2);
  EXPECT_EQ(r.transport.max_message_size, 256u * 1024u * 1024u);
  EXPECT_FALSE(r.fem.executable || r.fem.endpoint);
  EXPECT_FALSE(r.dem.executable || r.dem.endpoint);
  EXPECT_DOUBLE_EQ(r.final_reduction, 0.5);
  EXPECT_EQ(r.increments, 50u);
}

TEST(RunSettings, ServicesAndRounding) {
  const Case c = Case::from_string(
      "[fem]\nendpoint = \"tcp://127.0.0.1:7000\"\n[dem]\nexecutable = \"/opt/dem_service\"\n"
      "[transport]\nheartbeat = \"0.25 ms\"\nliveness = \"2 min\"\nmax_message_size = 1\n"
      "[run]\noutput_dir = \"out/runs\"\n",
      "s.toml", {"output.plots=false"});
  const RunSettings r = make_run_settings(c);
  ASSERT_TRUE(r.fem.endpoint.has_value());
  EXPECT_EQ(*r.fem.endpoint, "tcp://127.0.0.1:7000");
  EXPECT_FALSE(r.fem.executable.has_value());
  ASSERT_TRUE(r.dem.executable.has_value());
  EXPECT_EQ(*r.dem.executable, "/opt/dem_service");
  // A positive time never becomes a zero timeout.
  EXPECT_EQ(r.transport.heartbeat, std::chrono::milliseconds(1));
  EXPECT_EQ(r.transport.liveness, std::chrono::minutes(2));
  EXPECT_EQ(r.transport.max_message_size, 1u << 20);
  EXPECT_EQ(r.output_dir, std::filesystem::path("out/runs"));
  EXPECT_FALSE(r.plots);
}

}  // namespace
}  // namespace mushy::orchestrator

namespace mushy::orchestrator {
namespace {

// Every shipped case (cases/ and its subfolders, not cases/bad, not the *.sweep.toml) loads and
// translates into the setups and run settings the services get, so no case rots when a key changes.
TEST(ShippedCases, EveryOneTranslates) {
  int n = 0;
  for (const auto& f : std::filesystem::recursive_directory_iterator(MUSHY_CASES)) {
    if (f.path().extension() != ".toml" || f.path().parent_path().filename() == "bad") continue;
    // Sweep files name a case; tests/orchestrator/sweep_test.cc reads them.
    if (f.path().stem().extension() == ".sweep") continue;
    ++n;
    SCOPED_TRACE(f.path().string());
    const Case c = Case::load(f.path());
    EXPECT_NO_THROW(make_fem_setup(c));
    EXPECT_NO_THROW(make_dem_setup(c));
    EXPECT_NO_THROW(make_run_settings(c));
  }
  EXPECT_GE(n, 9);
}

// The 3D keys reach the DemSetup: the shape, HCP quench, the drag coefficient (unset by default:
// the scene decides), the viscous moment of [6.6] (8π when on, unset in auto), the billet's
// cell-update interval.
TEST(DemSetup, ThreeDimensionalKeysConverted) {
  const Case c = Case::from_string(
      "[geometry]\ndimension = \"axisymmetric\"\n[grains]\nshape = \"spheroid\"\n"
      "aspect_ratio = 1.67\n[packing]\nmethod = \"hcp-quench\"\nquench_interval = 40\n"
      "settle_steps = 7\n[liquid]\ndrag_coefficient = 12.566370614359172\n"
      "viscous_moment = \"on\"\nupdate_interval = 5\n[output]\nframes_at = [\"0 %\"]\n",
      "f.toml");
  const v1::DemSetup s = make_dem_setup(c);
  EXPECT_EQ(s.dimension(), v1::DIMENSION_AXISYMMETRIC);
  EXPECT_EQ(s.grains().shape(), v1::GRAIN_SHAPE_SPHEROID);
  EXPECT_EQ(s.packing().method(), v1::PACKING_METHOD_HCP_QUENCH);
  EXPECT_EQ(s.packing().quench_interval(), 40u);
  EXPECT_EQ(s.packing().settle_steps(), 7u);
  expect_rel(s.liquid().drag_coefficient(), 4.0 * 3.14159265358979323846);
  expect_rel(s.liquid().drag_moment_coefficient(), 8.0 * 3.14159265358979323846);
  EXPECT_EQ(s.liquid().update_interval(), 5u);
  const v1::DemSetup d = make_dem_setup(Case::from_string("", "f.toml"));
  EXPECT_FALSE(d.liquid().has_drag_moment_coefficient());  // auto: the scene decides
  EXPECT_FALSE(d.liquid().has_drag_coefficient());         // unset: the scene decides (4π or 6π)
}

TEST(RunSettings, ShapeAndDimensionMustAgree) {
  try {
    make_run_settings(Case::from_string(
        "[grains]\nshape = \"sphere\"\naspect_ratio = 1\n[output]\nframes_at = [\"0 %\"]\n",
        "f.toml"));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("needs geometry.dimension = axisymmetric"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mushy::orchestrator
