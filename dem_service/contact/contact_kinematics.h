#pragma once
// What a contact model is given and what it returns, both dimensions (Vec = Vec2 or Vec3): the
// models themselves are contact_model2d.h and contact_model3d.h.
namespace mushy::dem {

template <class Vec>
struct ContactKinematicsOf {
  Vec relative_velocity;  // of body 2 minus body 1, at the contact point
  double reduced_mass = 0.0;
  double friction = 0.0;  // μ for this pair
  double dt = 0.0;
};

template <class Vec>
struct ContactLoadOf {
  Vec force;                  // on body 2 (body 1 gets the opposite)
  double normal_force = 0.0;  // ≥ 0
  double dissipation = 0.0;   // power lost (W)
};

}  // namespace mushy::dem
