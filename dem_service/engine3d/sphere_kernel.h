#pragma once
// Shape kernels bridge the structure-of-arrays state to the contact geometry: one small type
// per grain shape with the same static members, chosen once per run and compiled into the
// engine's loops (Engine3D<Kernel>). A kernel provides
//   name, volume(a, b), inertia(mass, a, b) → {I_x, I_y, I_z} in the body frame,
//   pair(p, i, j, warm, counters)       grain-grain record, normal from i into j,
//   plane(p, i, point, normal)          grain against a plane (normal into the grain side),
//   segment(p, i, profile, s)           grain against frustum s of a revolved profile,
//   ring(p, i, profile, k)              grain against the ring edge of reflex node k,
//   width_across(p, i, dir)             ℓ, the projected length across a unit direction [4.24].
// `warm` is per-contact state an iterative method may keep (NaN = cold); spheres ignore it.
// The engine holds one kernel object, constructed from its Engine3DParams when the kernel has
// such a constructor (a kernel with options, as spheroid_kernel.h's; its members may then be
// non-static), else default-constructed.
// SpheroidKernel (spheroid_kernel.h) plugs in with the same members.
#include <cmath>
#include <cstddef>
#include <string_view>

#include "dem_service/engine3d/contact3d.h"
#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/particles/particles3d.h"
#include "dem_service/walls/revolved_profile.h"

namespace mushy::dem3d {

struct SphereKernel {
  static constexpr std::string_view name = "sphere";
  // Every grain's inertia is isotropic: the engine integrates with sphere_integrator.h.
  static constexpr bool kIsotropic = true;

  static double volume(double, double b) { return spheroid_volume(b, b); }
  static Vec3 inertia(double mass, double, double b) { return spheroid_inertia(mass, b, b); }

  // δ = r_i + r_j − |c_j − c_i|; coincident centres take the normal +x.
  static Contact3D pair(const Particles3D& p, std::size_t i, std::size_t j, double*,
                        GeometryCounters3D& count) {
    ++count.evaluations;
    const Vec3 ci = p.position(i), cj = p.position(j);
    const Vec3 d = cj - ci;
    const double dist = norm(d);
    Contact3D c;
    c.normal = dist > 0.0 ? d / dist : Vec3{1.0, 0.0, 0.0};
    c.overlap = p.b[i] + p.b[j] - dist;
    c.touching = c.overlap > 0.0;
    c.point = 0.5 * ((ci + c.normal * p.b[i]) + (cj - c.normal * p.b[j]));
    return c;
  }

  static Contact3D plane(const Particles3D& p, std::size_t i, Vec3 point, Vec3 normal) {
    const Vec3 c0 = p.position(i);
    Contact3D c;
    c.normal = normal;
    c.overlap = p.b[i] - dot(c0 - point, normal);
    c.touching = c.overlap > 0.0;
    c.point = c0 - normal * (p.b[i] - 0.5 * c.overlap);
    return c;
  }

  // The nearest point of a surface of revolution to a point lies in the point's meridian
  // half-plane, so the sphere-frustum contact is the 2D disc-segment contact there, lifted:
  // exact. Only when the centre projects inside the segment (else a ring or the neighbour).
  static Contact3D segment(const Particles3D& p, std::size_t i, const RevolvedProfile& w,
                           std::size_t s) {
    const Vec3 c0 = p.position(i);
    const Meridian m = meridian(c0);
    const Vec2 a = w.node(s), d = w.node(s + 1) - a;
    const double t = dot(m.rz - a, d) / norm2(d);
    if (t < 0.0 || t > 1.0) return {};
    const Vec2 n = w.inward_normal(s);
    Contact3D c;
    c.normal = lift(m, n);
    c.overlap = p.b[i] - dot(m.rz - a, n);
    c.touching = c.overlap > 0.0;
    c.point = c0 - c.normal * (p.b[i] - 0.5 * c.overlap);
    return c;
  }

  // The ring through node k: δ = r − distance to the ring, normal from the ring to the centre.
  static Contact3D ring(const Particles3D& p, std::size_t i, const RevolvedProfile& w,
                        std::size_t k) {
    const Vec3 c0 = p.position(i);
    const Meridian m = meridian(c0);
    const Vec2 v = m.rz - w.node(k);
    const double dist = norm(v);
    Contact3D c;
    c.normal = lift(m, dist > 0.0 ? v / dist : w.inward_normal(k));
    c.overlap = p.b[i] - dist;
    c.touching = c.overlap > 0.0;
    c.point = c0 - c.normal * (p.b[i] - 0.5 * c.overlap);
    return c;
  }

  static double width_across(const Particles3D& p, std::size_t i, Vec3) { return 2.0 * p.b[i]; }
};

}  // namespace mushy::dem3d
