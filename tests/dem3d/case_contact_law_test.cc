// The contact law a shipped case gets, through the real chain: case file → DemSetup
// (orchestrator/setup) → the scene's engine parameters → the registry. Each dimension gets the
// thesis's law by default: ½ K_n δ in plane strain [2.2], K_n δ for the spheroids of chapter 4
// [4.18]. Also through that chain: enumerated keys arrive as the engines' choices, and both
// dimensions take the schema's defaults and checks. The drag follows the scene: Stokes's whole 6π
// where it is the only liquid force, its 4π shear part with liquid cells, whose F_p [6.7] is the
// pressure part.
#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>
#include <string>
#include <variant>

#include "dem_service/contact/law_registry.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/scenes/billet_scene3d.h"
#include "dem_service/scenes/params3d.h"
#include "dem_service/scenes/plane_scene.h"
#include "orchestrator/setup/case_setup.h"
#include "support/case.h"

namespace mushy::dem {
namespace {

const std::string kSource = MUSHY_SOURCE_DIR;

double normal_stiffness_of(const ContactModelVariant<2>& m) {
  return std::visit([](const auto& x) { return x.normal_stiffness(); }, m);
}
double normal_stiffness_of(const ContactModelVariant<3>& m) {
  return std::visit([](const auto& x) { return x.normal_stiffness(); }, m);
}

TEST(CaseContactLaw, PlaneStrainCasesGetTheHalfSpringOfChapterTwo) {
  const v1::DemSetup s =
      orchestrator::make_dem_setup(Case::load(kSource + "/cases/plane_strain_capsule.toml"));
  const EngineParams p = PlaneScene::params_from(s);
  const auto model = make_contact_model<2>(p.normal_law, p.tangential_law, p.laws);
  EXPECT_DOUBLE_EQ(normal_stiffness_of(model), 0.5 * 65e9);  // ½ × 65 MN/mm
}

TEST(CaseContactLaw, SpheroidCasesGetTheFullSpringOfChapterFour) {
  for (const char* file : {"/cases/chapter4/spheroids_3d.toml", "/cases/billet_spheres_3d.toml",
                           "/cases/tests/small_spheroids_3d.toml"}) {
    const v1::DemSetup s = orchestrator::make_dem_setup(Case::load(kSource + file));
    const dem3d::Engine3DParams p = engine3d_params_from(s);
    const auto model = make_contact_model<3>(p.normal_law, p.tangential_law, p.laws);
    EXPECT_DOUBLE_EQ(normal_stiffness_of(model), p.laws.normal_stiffness) << file;
    EXPECT_DOUBLE_EQ(make_packing_model<3>(p.normal_law, p.laws).normal_stiffness(),
                     p.laws.normal_stiffness)
        << file;
  }
}

TEST(CaseDrag, DragAloneIsTheWholeStokesDrag) {
  for (const char* file :
       {"/cases/chapter4/spheroids_3d.toml", "/cases/tests/small_spheroids_3d.toml"}) {
    const v1::DemSetup s = orchestrator::make_dem_setup(Case::load(kSource + file));
    ASSERT_EQ(s.liquid().model(), v1::LIQUID_MODEL_DRAG) << file;
    EXPECT_DOUBLE_EQ(engine3d_params_from(s).drag_coefficient, 6.0 * std::numbers::pi) << file;
  }
}

// The billet's setup as the orchestrator sends it: the case's keys and the packing cylinder (its
// meridian profile).
dem3d::Billet3DParams billet_params(const Case& c) {
  v1::DemSetup s = orchestrator::make_dem_setup(c);
  auto* iface = s.mutable_initial_interface();
  for (double v : {0.0, 0.0, 2e-3, 0.0, 2e-3, 3e-3, 0.0, 3e-3}) iface->add_coords(v);
  iface->set_meridian(true);
  iface->set_lower_die(0.0);
  iface->set_upper_die(3e-3);
  return billet3d_params_from(s);
}

TEST(CaseDrag, WithLiquidCellsTheDragIsTheShearPartAndTheKeyOverrides) {
  const dem3d::Billet3DParams b =
      billet_params(Case::load(kSource + "/cases/billet_spheres_3d.toml"));
  // F_f of a grain of radius r at speed v: 4π η r v, against the 6π of drag alone.
  const double r = 1e-4, v = 1e-3;
  const double f = -liquid::drag_force_3d(b.liquid, r, {v, 0.0, 0.0}).x;
  EXPECT_NEAR(f, 4.0 * std::numbers::pi * b.liquid.viscosity * r * v, 1e-12 * f);

  const dem3d::Billet3DParams o = billet_params(Case::load(
      kSource + "/cases/billet_spheres_3d.toml", {"liquid.drag_coefficient=18.84955592153876"}));
  EXPECT_DOUBLE_EQ(o.liquid.drag_coefficient_3d, 6.0);
}

// Enumerated keys cross the wire as contract enums and reach the scenes' parameters.
TEST(CaseKeysReachTheScenes, EnumerationsArriveAsTheEnginesChoice) {
  const Case c2 = Case::from_string(
      "", "k.toml",
      {"packing.method=random-relax", "liquid.free_surface=alpha-shape",
       "contact.normal_law=linear-spring", "contact.tangential_law=frictionless"});
  const EngineParams p = PlaneScene::params_from(orchestrator::make_dem_setup(c2));
  EXPECT_EQ(p.packing, PackingMethod::kRandomRelax);
  EXPECT_TRUE(p.alpha_shape_surface);
  EXPECT_EQ(p.normal_law, "linear-spring");
  EXPECT_EQ(p.tangential_law, "frictionless");
  const Case c3 = Case::from_string("", "k.toml",
                                    {"geometry.dimension=axisymmetric", "grains.shape=spheroid",
                                     "grains.solid_fraction=60%", "packing.method=grow-relax"});
  EXPECT_EQ(engine3d_params_from(orchestrator::make_dem_setup(c3)).packing,
            dem3d::PackingMethod3D::kGrowRelax);
}

TEST(CaseKeysReachTheScenes, AnUnsetEnumIsRefusedNamingTheKeyAndItsValues) {
  v1::DemSetup s = orchestrator::make_dem_setup(Case::from_string("", "k.toml"));
  s.mutable_packing()->set_method(v1::PACKING_METHOD_UNSPECIFIED);
  try {
    PlaneScene::params_from(s);
    FAIL() << "an unset packing.method was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("packing.method"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("grow-relax, random-relax, hcp-quench"), std::string::npos)
        << e.what();
  }
}

// One default per key, the schema's: both dimensions get packing.max_steps and
// time.time_scaling as declared, and 3D refuses a time scaling below 1 as 2D does.
TEST(CaseKeysReachTheScenes, ThreeDimensionalScenesTakeTheSchemasDefaultsAndChecks) {
  const v1::DemSetup s2 = orchestrator::make_dem_setup(Case::from_string("", "k.toml"));
  const v1::DemSetup s3 = orchestrator::make_dem_setup(Case::from_string(
      "", "k.toml",
      {"geometry.dimension=axisymmetric", "grains.shape=spheroid", "grains.solid_fraction=60%"}));
  EXPECT_EQ(PlaneScene::params_from(s2).packing_max_steps, 2'000'000u);
  EXPECT_EQ(engine3d_params_from(s3).packing_max_steps, 2'000'000u);
  EXPECT_EQ(dem3d::Engine3DParams{}.packing_max_steps, EngineParams{}.packing_max_steps);
  EXPECT_EQ(time_scaling_from(s3.time()), 1.0);
  v1::TimeParams t = s3.time();
  t.set_time_scaling(0.0);  // unset: refused, not taken for 1
  EXPECT_THROW(time_scaling_from(t), std::invalid_argument);
  t.set_time_scaling(20.0);
  EXPECT_EQ(time_scaling_from(t), 20.0);
}

}  // namespace
}  // namespace mushy::dem

namespace mushy::dem {
namespace {

// liquid.flow through the chain (issue 13, defect 2): auto is the cavity's liquid in a capsule
// and the cells' in a billet; at-rest is kept selectable; cavity without a cavity and cells
// without cells are refused naming the key.
TEST(CaseLiquidFlow, AutoFollowsTheCavityInACapsuleAndTheCellsInABillet) {
  const EngineParams capsule = PlaneScene::params_from(
      orchestrator::make_dem_setup(Case::load(kSource + "/cases/plane_strain_capsule.toml")));
  EXPECT_EQ(capsule.liquid_flow, LiquidFlow::kAuto);
  EXPECT_TRUE(capsule.liquid_follows_cavity);
  EXPECT_FALSE(capsule.liquid_follows_cells);
  const std::string discs = kSource + "/cases/billet_discs_2d.toml";
  const EngineParams billet =
      PlaneScene::params_from(orchestrator::make_dem_setup(Case::load(discs)));
  EXPECT_FALSE(billet.liquid_follows_cavity);
  EXPECT_TRUE(billet.liquid_follows_cells);
  const EngineParams rest = PlaneScene::params_from(
      orchestrator::make_dem_setup(Case::load(discs, {"liquid.flow=\"at-rest\""})));
  EXPECT_EQ(rest.liquid_flow, LiquidFlow::kAtRest);
  EXPECT_FALSE(rest.liquid_follows_cells);
  const std::string spheres = kSource + "/cases/billet_spheres_3d.toml";
  EXPECT_TRUE(billet_params(Case::load(spheres)).liquid_follows_cells);
  EXPECT_FALSE(
      billet_params(Case::load(spheres, {"liquid.flow=\"at-rest\""})).liquid_follows_cells);
}

TEST(CaseLiquidFlow, CavityInABilletAndCellsWithoutCellsAreRefused) {
  const auto refused = [](const auto& make, const std::string& what) {
    try {
      make();
      ADD_FAILURE() << "accepted: " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const std::string discs = kSource + "/cases/billet_discs_2d.toml";
  const std::string spheres = kSource + "/cases/billet_spheres_3d.toml";
  refused(
      [&] {
        PlaneScene::params_from(
            orchestrator::make_dem_setup(Case::load(discs, {"liquid.flow=\"cavity\""})));
      },
      "liquid.flow = cavity needs a capsule's cavity");
  refused([&] { billet_params(Case::load(spheres, {"liquid.flow=\"cavity\""})); },
          "liquid.flow = cavity needs a capsule's cavity");
  refused(
      [&] {
        PlaneScene::params_from(orchestrator::make_dem_setup(
            Case::load(kSource + "/cases/plane_strain_capsule.toml", {"liquid.flow=\"cells\""})));
      },
      "liquid.flow = cells needs liquid cells");
}

}  // namespace
}  // namespace mushy::dem
