#pragma once
// Contact laws of the 3D engine by name, chosen once per run (std::visit outside the hot loop).
//   normal:     "linear-spring"      F_n = K_n δ + C_n Δv_n, as [4.18] is written (default)
//               "thesis-half-spring" ½ K_n δ per element, as the 2D engine reads [2.2]; it
//                                    also halves K_t (the 2D engine's [2.4])
//   tangential: "coulomb-spring" [4.19, 4.20], "frictionless"
// Damping ratios are fractions of critical for the pair's reduced mass (spec section 9: the
// thesis leaves C_n, C_t unstated).
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dem_service/engine/contact/law_registry.h"
#include "dem_service/engine3d/contact_law3d.h"

namespace mushy::dem3d {

using dem::LawParams;

using ContactModel3DVariant = std::variant<ContactModel3D<ThesisHalfSpring, CoulombSpring3D>,
                                           ContactModel3D<ThesisHalfSpring, Frictionless3D>>;
// What the packing relaxation minimises: elastic normal springs, no friction.
using PackingModel3D = ContactModel3D<ElasticNormal, Frictionless3D>;

std::vector<std::string> normal_law_names_3d();
std::vector<std::string> tangential_law_names_3d();
// Throws std::invalid_argument naming the unknown law or the bad coefficient.
ContactModel3DVariant make_contact_model_3d(std::string_view normal, std::string_view tangential,
                                            const LawParams& params);
PackingModel3D make_packing_model_3d(std::string_view normal, const LawParams& params);

}  // namespace mushy::dem3d
