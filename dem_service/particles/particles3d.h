#pragma once
// Grain state in 3D as a structure of arrays: the hot loops stream through each field.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/particles/staggered_allocator.h"

namespace mushy::dem3d {

// One per-grain array; staggered_allocator.h says why not std::vector<double>'s allocator.
using GrainField = std::vector<double, StaggeredAllocator<double>>;

struct Particles3D {
  // Kinematics: centre, orientation (body → space; body z is the symmetry axis), velocity and
  // angular velocity (space frame).
  GrainField x, y, z;
  GrainField qw, qx, qy, qz;
  GrainField vx, vy, vz;
  GrainField wx, wy, wz;
  // Loads of the current step (space frame).
  GrainField fx, fy, fz;
  GrainField tx, ty, tz;
  // Shape: a = semi-axis along the symmetry axis (αr for a prolate spheroid), b = the two
  // equal semi-axes (r); spheres have a == b.
  GrainField a, b;
  // Mass and principal inertia about the body z axis (i_axis) and across it (i_perp), already
  // multiplied by the mass-scaling factor.
  GrainField mass, i_axis, i_perp;

  std::size_t size() const { return x.size(); }

  // n grains at the origin, identity orientation, at rest, zero shape and mass.
  void resize(std::size_t n) {
    for (auto* v : fields()) v->assign(n, 0.0);
    qw.assign(n, 1.0);
  }
  void clear_loads() {
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) std::fill(v->begin(), v->end(), 0.0);
  }

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 omega(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  Vec3 torque(std::size_t i) const { return {tx[i], ty[i], tz[i]}; }
  Quaternion orientation(std::size_t i) const { return {qw[i], qx[i], qy[i], qz[i]}; }
  Vec3 axis(std::size_t i) const { return body_z(orientation(i)); }
  Vec3 inertia(std::size_t i) const { return {i_perp[i], i_perp[i], i_axis[i]}; }
  double bounding_radius(std::size_t i) const { return std::max(a[i], b[i]); }

  void set_position(std::size_t i, Vec3 v) { x[i] = v.x, y[i] = v.y, z[i] = v.z; }
  void set_velocity(std::size_t i, Vec3 v) { vx[i] = v.x, vy[i] = v.y, vz[i] = v.z; }
  void set_omega(std::size_t i, Vec3 v) { wx[i] = v.x, wy[i] = v.y, wz[i] = v.z; }
  void set_orientation(std::size_t i, Quaternion q) {
    qw[i] = q.w, qx[i] = q.x, qy[i] = q.y, qz[i] = q.z;
  }
  void add_force(std::size_t i, Vec3 f) { fx[i] += f.x, fy[i] += f.y, fz[i] += f.z; }
  void add_torque(std::size_t i, Vec3 t) { tx[i] += t.x, ty[i] += t.y, tz[i] += t.z; }

  std::vector<GrainField*> fields() {
    return {&x,  &y,  &z,  &qw, &qx, &qy, &qz, &vx, &vy, &vz,   &wx,     &wy,
            &wz, &fx, &fy, &fz, &tx, &ty, &tz, &a,  &b,  &mass, &i_axis, &i_perp};
  }
};

}  // namespace mushy::dem3d
