#pragma once
// A granular contact model = one normal sub-model + one tangential sub-model. It sees only the
// contact record (shapes/contact2d.h), never the shapes that produced it.
#include "dem_service/contact/contact_kinematics.h"
#include "dem_service/contact/tangential_laws2d.h"
#include "dem_service/shapes/2d/contact2d.h"
#include "support/vec2.h"

namespace mushy::dem {

using ContactKinematics = ContactKinematicsOf<Vec2>;
using ContactLoad = ContactLoadOf<Vec2>;

template <class Normal, class Tangential>
struct ContactModel {
  Normal normal;
  Tangential tangential;

  double normal_stiffness() const { return normal.stiffness; }
  double tangential_stiffness() const { return tangential.stiffness; }

  // gamma: the contact's tangential history, updated in place.
  ContactLoad evaluate(const Contact2D& c, const ContactKinematics& k, double& gamma) const {
    const Vec2 t = perp(c.normal);
    const double vn = dot(k.relative_velocity, c.normal);  // > 0 while separating
    const double fn = normal.force(c.overlap, -vn, k.reduced_mass);
    const TangentialResult ft =
        tangential.force(gamma, dot(k.relative_velocity, t), k.dt, fn, k.friction, k.reduced_mass);
    ContactLoad load;
    load.force = c.normal * fn + t * ft.force;
    load.normal_force = fn;
    const double elastic = normal.stiffness * c.overlap;
    // The dashpot's share of the normal force does work -(fn - kδ)·vn on the pair.
    load.dissipation = ft.dissipation + (fn - elastic) * (-vn);
    return load;
  }
};

}  // namespace mushy::dem
