// The contact law a shipped case gets, through the real chain: case file → DemSetup
// (orchestrator/setup) → the scene's engine parameters → the registry. Each dimension gets the
// thesis's law by default: ½ K_n δ in plane strain [2.2], K_n δ for the spheroids of chapter 4
// [4.18].
#include <gtest/gtest.h>

#include <variant>

#include "dem_service/contact/law_registry.h"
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

}  // namespace
}  // namespace mushy::dem
