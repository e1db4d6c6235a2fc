#pragma once
// Contact models in 3D [4.16–4.23]. The normal sub-models are shared with 2D (normal_laws.h:
// scalar force from overlap, closing speed and reduced mass); the tangential spring is a 3D
// vector carried in the contact's history, turned onto the current tangent plane every step.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string_view>

#include "dem_service/contact/contact_kinematics.h"
#include "dem_service/contact/normal_laws.h"
#include "dem_service/shapes/3d/contact3d.h"
#include "support/vec3.h"

namespace mushy::dem3d {

using dem::Contact3D;
using dem::ElasticNormal;
using dem::SpringDashpot;
using ::mushy::Vec3;

struct TangentialResult3D {
  Vec3 force;                // on body 2
  double dissipation = 0.0;  // W, dashpot and sliding
};

// [4.19, 4.20]: trial F'_t = −(K_t (γ + Δv_t Δt) + C_t Δv_t), capped at μ|F_n| (sliding, the
// spring then reset to the slip limit so it never stores more than μ F_n / K_t).
// γ is a vector: before the increment it is rotated onto the tangent plane of the current
// normal, keeping its length (the contact plane turns as the bodies roll and spin).
struct CoulombSpring3D {
  double stiffness = 0.0;      // N/m
  double damping_ratio = 0.0;  // of critical, for the pair's reduced mass

  TangentialResult3D force(Vec3& gamma, Vec3 n, Vec3 slip, double dt, double normal_force,
                           double friction, double reduced_mass) const {
    const double len = norm(gamma);
    if (len > 0.0) {
      gamma -= n * dot(n, gamma);
      const double kept = norm(gamma);
      gamma = kept > 0.0 ? gamma * (len / kept) : Vec3{};
    }
    gamma += slip * dt;
    const double c = 2.0 * damping_ratio * std::sqrt(reduced_mass * stiffness);
    Vec3 f = -(gamma * stiffness + slip * c);
    const double limit = friction * normal_force;
    TangentialResult3D r;
    // |f| ≤ limit for certain when |f|² is below limit² by more than rounding can reach (limit²
    // a normal number: no underflow or overflow): no square root for a sticking contact. Near
    // and past the limit the test is |f| > limit as always, so the outcome is the same bits.
    const double f2 = norm2(f), l2 = limit * limit;
    const bool sticks = l2 >= std::numeric_limits<double>::min() &&
                        l2 <= std::numeric_limits<double>::max() && f2 <= l2 * (1.0 - 1e-12);
    const double magnitude = sticks ? 0.0 : std::sqrt(f2);
    if (!sticks && magnitude > limit) {
      f = magnitude > 0.0 ? f * (limit / magnitude) : Vec3{};
      gamma = stiffness > 0.0 ? f * (-1.0 / stiffness) : Vec3{};
      r.dissipation = -dot(f, slip);
    } else {
      r.dissipation = c * norm2(slip);
    }
    r.dissipation = std::max(r.dissipation, 0.0);
    r.force = f;
    return r;
  }
  double energy(Vec3 gamma) const { return 0.5 * stiffness * norm2(gamma); }
};

struct Frictionless3D {
  double stiffness = 0.0;
  double damping_ratio = 0.0;
  TangentialResult3D force(Vec3&, Vec3, Vec3, double, double, double, double) const { return {}; }
  double energy(Vec3) const { return 0.0; }
};

using ContactKinematics3D = dem::ContactKinematicsOf<Vec3>;
using ContactLoad3D = dem::ContactLoadOf<Vec3>;

template <class Normal, class Tangential>
struct ContactModel3D {
  Normal normal;
  Tangential tangential;

  double normal_stiffness() const { return normal.stiffness; }
  double tangential_stiffness() const { return tangential.stiffness; }

  // [4.18]: F_n = K_n δ n + C_n Δv_n (never pulling); [4.19, 4.20] tangential; gamma is the
  // contact's history, updated in place.
  ContactLoad3D evaluate(const Contact3D& c, const ContactKinematics3D& k, Vec3& gamma) const {
    const double vn = dot(k.relative_velocity, c.normal);  // > 0 while separating
    const double fn = normal.force(c.overlap, -vn, k.reduced_mass);
    const Vec3 slip = k.relative_velocity - c.normal * vn;
    const TangentialResult3D ft =
        tangential.force(gamma, c.normal, slip, k.dt, fn, k.friction, k.reduced_mass);
    ContactLoad3D load;
    load.force = c.normal * fn + ft.force;
    load.normal_force = fn;
    load.dissipation = ft.dissipation + (fn - normal.stiffness * c.overlap) * (-vn);
    return load;
  }
  double energy(double overlap, Vec3 gamma) const {
    return (overlap > 0.0 ? normal.energy(overlap) : 0.0) + tangential.energy(gamma);
  }
};

}  // namespace mushy::dem3d
