// The one contact-law registry (dem_service/contact/law_registry.h): every registered law is
// offered in both dimensions, each name puts its stated factor on the springs, and an unknown
// name is refused with the registered ones.
#include "dem_service/contact/law_registry.h"

#include <gtest/gtest.h>

#include <variant>

#include "mushy/v1/mushy.pb.h"
#include "proto/enum_names.h"

namespace mushy::dem {
namespace {

const LawParams kParams{65e6 * 1e3, 15e6 * 1e3, 0.0, 0.0};  // 65 MN/mm, 15 MN/mm, no damping

// Normal force, tangential force after a slip of 1e-9 m, for a still pair at overlap 1e-6 m.
template <int dim>
std::pair<double, double> forces(const ContactModelVariant<dim>& model) {
  return std::visit(
      [](const auto& m) {
        if constexpr (dim == 2) {
          Contact2D c{true, 1e-6, {0.0, 1.0}, {}, true, 0};
          double gamma = 0.0;
          const ContactKinematics k{{1e-3, 0.0}, 1e-9, 1.0, 1e-6};  // slip 1e-3 m/s for 1e-6 s
          const ContactLoad l = m.evaluate(c, k, gamma);
          return std::pair{l.normal_force, -l.force.x};
        } else {
          Contact3D c{true, 1e-6, {0.0, 0.0, 1.0}, {}, true, 0};
          Vec3 gamma{};
          const dem3d::ContactKinematics3D k{{1e-3, 0.0, 0.0}, 1e-9, 1.0, 1e-6};
          const dem3d::ContactLoad3D l = m.evaluate(c, k, gamma);
          return std::pair{l.normal_force, -l.force.x};
        }
      },
      model);
}

template <int dim>
void every_law_is_offered() {
  for (const auto& n : normal_law_names())
    for (const auto& t : tangential_law_names()) {
      const auto model = make_contact_model<dim>(n, t, kParams);
      const auto [fn, ft] = forces<dim>(model);
      // thesis: chapter 2's half spring in 2D [2.2], chapter 4's full spring in 3D [4.18].
      const double s = n == "thesis-half-spring" || (n == "thesis" && dim == 2) ? 0.5 : 1.0;
      EXPECT_DOUBLE_EQ(fn, s * kParams.normal_stiffness * 1e-6) << dim << "D " << n << "/" << t;
      EXPECT_DOUBLE_EQ(ft, t == "frictionless" ? 0.0 : s * kParams.tangential_stiffness * 1e-9)
          << dim << "D " << n << "/" << t;
      EXPECT_DOUBLE_EQ(make_packing_model<dim>(n, kParams).normal_stiffness(),
                       s * kParams.normal_stiffness);
    }
}

TEST(LawRegistry, EveryRegisteredLawIsOfferedInBothDimensionsWithItsSpringFactor) {
  ASSERT_EQ(normal_law_names().size(), 3u);
  every_law_is_offered<2>();
  every_law_is_offered<3>();
}

TEST(LawRegistry, UnknownLawsAreRefusedWithTheRegisteredOnes) {
  try {
    make_contact_model<3>("hertz", "coulomb-spring", kParams);
    FAIL() << "accepted an unknown law";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "'hertz'; registered: thesis, thesis-half-spring, linear-spring"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(make_contact_model<2>("linear-spring", "sticky", kParams), std::invalid_argument);
  LawParams bad = kParams;
  bad.normal_stiffness = 0.0;
  EXPECT_THROW(make_packing_model<2>("linear-spring", bad), std::invalid_argument);
}

// The case's contact.normal_law / tangential_law values are the contract's enums
// (proto/enum_names.h), which the scenes hand the registry by name: the two lists must agree.
TEST(LawRegistry, TheContractOffersExactlyTheRegisteredLaws) {
  EXPECT_EQ(contract::key_values<v1::ContactNormalLaw>(), normal_law_names());
  EXPECT_EQ(contract::key_values<v1::ContactTangentialLaw>(), tangential_law_names());
}

}  // namespace
}  // namespace mushy::dem
