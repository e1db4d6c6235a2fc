#pragma once
// The one place where contact laws are registered by name. A run picks a combination once;
// the engine then runs a loop compiled for exactly that combination (std::visit, no virtual
// call per pair). To add a law: write the sub-model beside the others, add its name below and
// its combinations to ContactModelVariant.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dem_service/engine/contact/contact_model.h"
#include "dem_service/engine/contact/normal_laws.h"
#include "dem_service/engine/contact/tangential_laws.h"

namespace mushy::dem {

struct LawParams {
  double normal_stiffness = 0.0;      // K_n (N/m) as the thesis writes it
  double tangential_stiffness = 0.0;  // K_t (N/m)
  double normal_damping_ratio = 0.0;
  double tangential_damping_ratio = 0.0;
};

using ContactModelVariant = std::variant<ContactModel<ThesisHalfSpring, CoulombSpring>,
                                         ContactModel<ThesisHalfSpring, Frictionless>>;
using PackingModel = ContactModel<ElasticNormal, Frictionless>;

std::vector<std::string> normal_law_names();
std::vector<std::string> tangential_law_names();
// Throws std::invalid_argument naming the unknown law and the registered ones.
ContactModelVariant make_contact_model(std::string_view normal, std::string_view tangential,
                                       const LawParams& params);
PackingModel make_packing_model(const LawParams& params);

}  // namespace mushy::dem
