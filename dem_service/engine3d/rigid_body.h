#pragma once
// Rigid-body mass properties and the rotation update of the 3D engine.
//
// Rotation scheme: Euler's equations in the body frame, integrated by the symmetric splitting
// of the free rigid body (McLachlan 1993; Dullweber, Leimkuhler & McLachlan 1997, J. Chem. Phys.
// 107, 5840 — the scheme behind NO_SQUISH, Miller et al. 2002). The torque is applied as a kick
// to the angular momentum (as the 2D engine kicks ω), then the torque-free motion over Δt is the
// composition of exact rotations about the body axes, x(Δt/2) y(Δt/2) z(Δt) y(Δt/2) x(Δt/2):
// each is the exact flow of one term L_k²/(2I_k) of the kinetic energy. Why this one:
// * the quaternion is updated by products of unit quaternions only, so it stays normalised
//   (to round-off, removed by a renormalisation each step) without a projection that would
//   perturb the dynamics;
// * it is symplectic and time-reversible: |L| is conserved exactly by every sub-step and the
//   energy error stays bounded (no drift) over arbitrarily many periods, which first-order
//   quaternion-derivative schemes (q += ½ q⊗ω Δt, renormalised) do not give;
// * it is second order, explicit, and costs five sin/cos pairs; for an isotropic body
//   (spheres) it collapses to one exact rotation about ω.
#include <cmath>
#include <numbers>

#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

// Spheroid with semi-axis a along its symmetry axis and b across it (a sphere when a == b).
inline double spheroid_volume(double a, double b) {
  return 4.0 / 3.0 * std::numbers::pi * a * b * b;
}
// Principal moments {across, across, along} the symmetry axis: I_axis = 2/5 m b²,
// I_perp = 1/5 m (a² + b²).
// A sphere (a == b) gets three bitwise-equal moments, so the integrator takes its isotropic path.
inline Vec3 spheroid_inertia(double mass, double a, double b) {
  if (a == b) {
    const double i = 0.4 * mass * b * b;
    return {i, i, i};
  }
  const double perp = 0.2 * mass * (a * a + b * b);
  return {perp, perp, 0.4 * mass * b * b};
}

namespace internal {
// Rotate the body by angle θ about its own axis k (0, 1, 2): q ← q ⊗ r_k(θ); the body-frame
// angular momentum turns the other way, L_b ← R_k(θ)ᵀ L_b, so that L in space is unchanged.
inline void body_axis_rotation(Quaternion& q, Vec3& lb, int k, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double ch = std::cos(0.5 * theta), sh = std::sin(0.5 * theta);
  switch (k) {
    case 0:
      q = q * Quaternion{ch, sh, 0.0, 0.0};
      lb = {lb.x, c * lb.y + s * lb.z, -s * lb.y + c * lb.z};
      break;
    case 1:
      q = q * Quaternion{ch, 0.0, sh, 0.0};
      lb = {c * lb.x - s * lb.z, lb.y, s * lb.x + c * lb.z};
      break;
    default:
      q = q * Quaternion{ch, 0.0, 0.0, sh};
      lb = {c * lb.x + s * lb.y, -s * lb.x + c * lb.y, lb.z};
      break;
  }
}
}  // namespace internal

// One step of the rotation: ω (space frame) and q in, out after Δt under the torque T (space
// frame), with principal inertia I = {I_x, I_y, I_z} in the body frame.
inline void rotate_rigid_body(Quaternion& q, Vec3& omega, Vec3 torque, Vec3 inertia, double dt) {
  if (inertia.x == inertia.y && inertia.y == inertia.z) {
    // Isotropic: L = I ω in any frame; the free motion is one rotation about ω.
    omega += torque * (dt / inertia.x);
    q = renormalized(Quaternion::from_rotation_vector(omega * dt) * q);
    return;
  }
  // Kick: the space-frame angular momentum takes the torque's impulse; then to the body frame.
  Vec3 lb = hadamard(inertia, rotate_inverse(q, omega)) + rotate_inverse(q, torque * dt);
  const double h = 0.5 * dt;
  internal::body_axis_rotation(q, lb, 0, lb.x / inertia.x * h);
  internal::body_axis_rotation(q, lb, 1, lb.y / inertia.y * h);
  internal::body_axis_rotation(q, lb, 2, lb.z / inertia.z * dt);
  internal::body_axis_rotation(q, lb, 1, lb.y / inertia.y * h);
  internal::body_axis_rotation(q, lb, 0, lb.x / inertia.x * h);
  q = renormalized(q);
  omega = rotate(q, Vec3{lb.x / inertia.x, lb.y / inertia.y, lb.z / inertia.z});
}

// Kinetic energy of rotation ½ ωᵀ I ω and the space-frame angular momentum.
inline double rotational_energy(Quaternion q, Vec3 omega, Vec3 inertia) {
  const Vec3 wb = rotate_inverse(q, omega);
  return 0.5 * dot(wb, hadamard(inertia, wb));
}
inline Vec3 angular_momentum(Quaternion q, Vec3 omega, Vec3 inertia) {
  return rotate(q, hadamard(inertia, rotate_inverse(q, omega)));
}

}  // namespace mushy::dem3d
