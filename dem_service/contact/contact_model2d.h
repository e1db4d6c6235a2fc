#pragma once
// A granular contact model = one normal sub-model + one tangential sub-model. It sees only the
// contact record (shapes/contact2d.h), never the shapes that produced it.
#include "dem_service/contact/tangential_laws2d.h"
#include "dem_service/shapes/2d/contact2d.h"
#include "support/vec2.h"

namespace mushy::dem {

struct ContactKinematics {
  Vec2 relative_velocity;  // of body 2 minus body 1, at the contact point
  double reduced_mass = 0.0;
  double friction = 0.0;  // μ for this pair
  double dt = 0.0;
};

struct ContactLoad {
  Vec2 force;                 // on body 2 (body 1 gets the opposite)
  double normal_force = 0.0;  // ≥ 0
  double dissipation = 0.0;   // power lost (W)
  double energy = 0.0;        // stored in the springs (J)
};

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
    load.energy = normal.energy(c.overlap) + tangential.energy(gamma);
    return load;
  }
};

}  // namespace mushy::dem
