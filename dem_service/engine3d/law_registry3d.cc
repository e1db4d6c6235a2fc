#include "dem_service/engine3d/law_registry3d.h"

#include <stdexcept>

namespace mushy::dem3d {
namespace {

constexpr std::string_view kLinear = "linear-spring";
constexpr std::string_view kHalf = "thesis-half-spring";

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

// The factor on K_n and K_t of a normal law name.
double spring_factor(std::string_view normal) {
  if (normal == kLinear) return 1.0;
  if (normal == kHalf) return 0.5;
  throw std::invalid_argument("unknown normal contact law '" + std::string(normal) +
                              "' (3D); registered: " + join(normal_law_names_3d()));
}

}  // namespace

std::vector<std::string> normal_law_names_3d() {
  return {std::string(kLinear), std::string(kHalf)};
}

std::vector<std::string> tangential_law_names_3d() {
  return {std::string(CoulombSpring3D::name), std::string(Frictionless3D::name)};
}

ContactModel3DVariant make_contact_model_3d(std::string_view normal, std::string_view tangential,
                                            const LawParams& p) {
  check_params(p);
  const double s = spring_factor(normal);
  const ThesisHalfSpring n{s * p.normal_stiffness, p.normal_damping_ratio};
  if (tangential == CoulombSpring3D::name)
    return ContactModel3D<ThesisHalfSpring, CoulombSpring3D>{
        n, CoulombSpring3D{s * p.tangential_stiffness, p.tangential_damping_ratio}};
  if (tangential == Frictionless3D::name)
    return ContactModel3D<ThesisHalfSpring, Frictionless3D>{n, Frictionless3D{}};
  throw std::invalid_argument("unknown tangential contact law '" + std::string(tangential) +
                              "' (3D); registered: " + join(tangential_law_names_3d()));
}

PackingModel3D make_packing_model_3d(std::string_view normal, const LawParams& p) {
  check_params(p);
  return PackingModel3D{ElasticNormal{spring_factor(normal) * p.normal_stiffness},
                        Frictionless3D{}};
}

}  // namespace mushy::dem3d
