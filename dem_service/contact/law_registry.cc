#include "dem_service/contact/law_registry.h"

#include <stdexcept>

namespace mushy::dem {
namespace {

constexpr std::string_view kThesis = "thesis";
constexpr std::string_view kHalfSpring = "thesis-half-spring";
constexpr std::string_view kLinearSpring = "linear-spring";
constexpr std::string_view kCoulomb = "coulomb-spring";
constexpr std::string_view kFrictionless = "frictionless";

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void check_params(const LawParams& p) {
  if (!(p.normal_stiffness > 0.0))
    throw std::invalid_argument("contact.normal_stiffness must be positive");
  if (!(p.tangential_stiffness >= 0.0))
    throw std::invalid_argument("contact.tangential_stiffness must be zero or positive");
  for (double z : {p.normal_damping_ratio, p.tangential_damping_ratio})
    if (!(z >= 0.0 && z <= 1.0))
      throw std::invalid_argument("contact damping ratios must be in [0, 1]");
}

// The factor a normal law's name puts on K_n and K_t in `dim` dimensions: chapter 2 halves the
// springs [2.2, 2.4], chapter 4 does not [4.18, 4.20].
template <int dim>
double spring_factor(std::string_view normal) {
  if (normal == kThesis) return dim == 2 ? 0.5 : 1.0;
  if (normal == kHalfSpring) return 0.5;
  if (normal == kLinearSpring) return 1.0;
  throw std::invalid_argument("unknown normal contact law '" + std::string(normal) +
                              "'; registered: " + join(normal_law_names()));
}

}  // namespace

std::vector<std::string> normal_law_names() {
  return {std::string(kThesis), std::string(kHalfSpring), std::string(kLinearSpring)};
}

std::vector<std::string> tangential_law_names() {
  return {std::string(kCoulomb), std::string(kFrictionless)};
}

template <int dim>
ContactModelVariant<dim> make_contact_model(std::string_view normal, std::string_view tangential,
                                            const LawParams& p) {
  check_params(p);
  const double s = spring_factor<dim>(normal);
  const SpringDashpot n{s * p.normal_stiffness, p.normal_damping_ratio};
  using L = Laws<dim>;
  if (tangential == kCoulomb)
    return typename L::template Model<SpringDashpot, typename L::Coulomb>{
        n, typename L::Coulomb{s * p.tangential_stiffness, p.tangential_damping_ratio}};
  if (tangential == kFrictionless)
    return typename L::template Model<SpringDashpot, typename L::None>{n, typename L::None{}};
  throw std::invalid_argument("unknown tangential contact law '" + std::string(tangential) +
                              "'; registered: " + join(tangential_law_names()));
}

template <int dim>
PackingModel<dim> make_packing_model(std::string_view normal, const LawParams& p) {
  check_params(p);
  return PackingModel<dim>{ElasticNormal{spring_factor<dim>(normal) * p.normal_stiffness},
                           typename Laws<dim>::None{}};
}

template ContactModelVariant<2> make_contact_model<2>(std::string_view, std::string_view,
                                                      const LawParams&);
template ContactModelVariant<3> make_contact_model<3>(std::string_view, std::string_view,
                                                      const LawParams&);
template PackingModel<2> make_packing_model<2>(std::string_view, const LawParams&);
template PackingModel<3> make_packing_model<3>(std::string_view, const LawParams&);

}  // namespace mushy::dem
