#include "dem_service/engine/contact/law_registry.h"

#include <stdexcept>

namespace mushy::dem {
namespace {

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

}  // namespace

std::vector<std::string> normal_law_names() {
  return {std::string(ThesisHalfSpring::name)};
}

std::vector<std::string> tangential_law_names() {
  return {std::string(CoulombSpring::name), std::string(Frictionless::name)};
}

ContactModelVariant make_contact_model(std::string_view normal, std::string_view tangential,
                                       const LawParams& p) {
  check_params(p);
  if (normal != ThesisHalfSpring::name)
    throw std::invalid_argument("unknown normal contact law '" + std::string(normal) +
                                "'; registered: " + join(normal_law_names()));
  // [2.2], [2.4]: each element carries half of the pair's spring.
  const ThesisHalfSpring n{0.5 * p.normal_stiffness, p.normal_damping_ratio};
  if (tangential == CoulombSpring::name)
    return ContactModel<ThesisHalfSpring, CoulombSpring>{
        n, CoulombSpring{0.5 * p.tangential_stiffness, p.tangential_damping_ratio}};
  if (tangential == Frictionless::name)
    return ContactModel<ThesisHalfSpring, Frictionless>{n, Frictionless{}};
  throw std::invalid_argument("unknown tangential contact law '" + std::string(tangential) +
                              "'; registered: " + join(tangential_law_names()));
}

PackingModel make_packing_model(const LawParams& p) {
  check_params(p);
  return PackingModel{ElasticNormal{0.5 * p.normal_stiffness}, Frictionless{}};
}

}  // namespace mushy::dem
