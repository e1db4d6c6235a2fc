#pragma once
// The one place where contact laws are registered by name, for both dimensions. A run picks a
// combination once; the engine then runs a loop compiled for exactly that combination
// (std::visit, no virtual call per pair).
//
//   normal:     "thesis"              the thesis's law of the run's dimension: thesis-half-spring
//                                     in 2D [2.2], linear-spring in 3D [4.18] (the default)
//               "thesis-half-spring"  ½ K_n δ per element, as [2.2] reads (two elements share
//                                     one overlap); it also halves K_t, as [2.4] does
//               "linear-spring"       K_n δ + C_n Δv_n, as [4.18] is written; K_t as [4.20]
//   tangential: "coulomb-spring"      [2.4] in 2D, [4.19, 4.20] in 3D
//               "frictionless"
// Damping ratios are fractions of critical for the pair's reduced mass (spec section 9: the
// thesis leaves C_n, C_t unstated).
//
// To add a law: write its sub-model beside the others (normal_laws.h; tangential_laws2d.h and
// contact_model3d.h), add its name to the lists in law_registry.cc and its combinations to
// ContactModelVariant below; both engines then offer it.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dem_service/contact/contact_model2d.h"
#include "dem_service/contact/contact_model3d.h"
#include "dem_service/contact/normal_laws.h"
#include "dem_service/contact/tangential_laws2d.h"

namespace mushy::dem {

struct LawParams {
  double normal_stiffness = 0.0;      // K_n (N/m) as the thesis writes it
  double tangential_stiffness = 0.0;  // K_t (N/m)
  double normal_damping_ratio = 0.0;
  double tangential_damping_ratio = 0.0;
};

// The models of one dimension. The normal laws are shared; the contact record and the
// tangential history differ (a scalar along the 2D tangent, a vector in the 3D tangent plane).
template <int dim>
struct Laws;
template <>
struct Laws<2> {
  template <class Normal, class Tangential>
  using Model = ContactModel<Normal, Tangential>;
  using Coulomb = CoulombSpring;
  using None = Frictionless;
};
template <>
struct Laws<3> {
  template <class Normal, class Tangential>
  using Model = dem3d::ContactModel3D<Normal, Tangential>;
  using Coulomb = dem3d::CoulombSpring3D;
  using None = dem3d::Frictionless3D;
};

template <int dim>
using ContactModelVariant =
    std::variant<typename Laws<dim>::template Model<SpringDashpot, typename Laws<dim>::Coulomb>,
                 typename Laws<dim>::template Model<SpringDashpot, typename Laws<dim>::None>>;
// What the packing relaxation minimises: elastic normal springs, no friction.
template <int dim>
using PackingModel = typename Laws<dim>::template Model<ElasticNormal, typename Laws<dim>::None>;

std::vector<std::string> normal_law_names();
std::vector<std::string> tangential_law_names();
// Throw std::invalid_argument naming the unknown law (and the registered ones) or the bad
// coefficient.
template <int dim>
ContactModelVariant<dim> make_contact_model(std::string_view normal, std::string_view tangential,
                                            const LawParams& params);
template <int dim>
PackingModel<dim> make_packing_model(std::string_view normal, const LawParams& params);

}  // namespace mushy::dem
