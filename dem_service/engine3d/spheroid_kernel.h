#pragma once
// The prolate-spheroid shape kernel [4.1–4.17]: the 3D engine's state handed to the contact
// geometry of shapes/3d/ (same members as SphereKernel, see sphere_kernel.h). Grain i is the
// spheroid with semi-axis a[i] along its body z axis and b[i] across it.
//   pair     contact_spheroid_pair: the exact separation pre-tests (the centre-line plane,
//            then with kCapsule the axis-capsule distance and the plane along the capsules'
//            closest-point direction, capsule_bound.h), then the method of
//            Engine3DParams::pair_method (common normal [4.9–4.15] with a Perram–Wertheim
//            fallback, or Perram–Wertheim), warm-started from the contact's history (*warm:
//            s / a_i of the axis point for the common normal, λ for Perram–Wertheim);
//            failures of the method and of its fallback are counted, the record still used.
//   plane    contact_spheroid_plane: the deepest point, δ of [4.2–4.8] (closed form).
//   segment  contact_frustum: the deepest point against the revolved segment (fixed point in
//            the azimuth, converged within contact_tolerance, else converged = false); with
//            kCapsule skipped (empty record, not touching) when frustum_depth_bound() ≤ 0.
//   ring     contact_ring: the deepest ring point (scan + golden section).
//   width_across  ℓ of the drag [4.24]: the projected length across the motion.
// Vectors pass unchanged (math3d.h's Vec3 is support/vec3.h's); the orientation is converted to
// support/quaternion.h's Quaternion (the same four numbers).
#include <cstddef>
#include <string_view>

#include "dem_service/engine3d/contact3d.h"
#include "dem_service/engine3d/engine3d_params.h"
#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/particles/particles3d.h"
#include "dem_service/shapes/3d/frustum.h"
#include "dem_service/shapes/3d/spheroid.h"
#include "dem_service/shapes/3d/spheroid_contact.h"
#include "dem_service/shapes/3d/spheroid_plane.h"
#include "dem_service/walls/revolved_profile.h"

namespace mushy::dem3d {

// Pretest: which exact pre-tests run before the iterative geometry (SpheroidKernel: all of them;
// SpheroidKernelCentreLine: the original centre-line test only, kept to measure and check the
// pre-test against: a pair is touching under one iff under the other, so the engines agree to
// the pair methods' convergence tolerance — only warm starts differ).
template <dem::SpheroidPretest Pretest>
class BasicSpheroidKernel {
 public:
  static constexpr std::string_view name = "spheroid";
  static constexpr dem::SpheroidPretest pretest = Pretest;

  BasicSpheroidKernel() = default;
  explicit BasicSpheroidKernel(const Engine3DParams& p)
      : method_(p.pair_method == PairMethod3D::kCommonNormal
                    ? dem::SpheroidPairMethod::kCommonNormal
                    : dem::SpheroidPairMethod::kPerramWertheim) {
    options_.max_iterations = p.contact_max_iterations;
    options_.tolerance = p.contact_tolerance;
    options_.secant_acceleration = p.contact_secant_acceleration;
  }

  static double volume(double a, double b) { return spheroid_volume(a, b); }
  static Vec3 inertia(double mass, double a, double b) { return spheroid_inertia(mass, a, b); }

  static dem::Spheroid spheroid(const Particles3D& p, std::size_t i) {
    return {p.position(i), p.orientation(i), p.a[i], p.b[i]};
  }

  Contact3D pair(const Particles3D& p, std::size_t i, std::size_t j, double* warm,
                 GeometryCounters3D& count) const {
    dem::SpheroidPairCounters c;
    const Contact3D r = dem::contact_spheroid_pair(spheroid(p, i), spheroid(p, j), method_,
                                                   options_, warm, c, Pretest);
    count.evaluations += c.evaluations;
    count.failures += c.failures;
    count.fallback_failures += c.fallback_failures;
    return r;
  }

  static Contact3D plane(const Particles3D& p, std::size_t i, Vec3 point, Vec3 normal) {
    return dem::contact_spheroid_plane(spheroid(p, i), point, normal);
  }

  // The profile's segments are validated (distinct nodes, r ≥ 0) and its normals unit, so the
  // frustum is built directly rather than through make_frustum's checks.
  Contact3D segment(const Particles3D& p, std::size_t i, const RevolvedProfile& w,
                    std::size_t s) const {
    const dem::FrustumSegment f{w.node(s), w.node(s + 1), w.inward_normal(s)};
    const dem::Spheroid g = spheroid(p, i);
    if (Pretest == dem::SpheroidPretest::kCapsule && dem::frustum_depth_bound(g, f) <= 0.0)
      return {};
    return dem::contact_frustum(g, f, options_);
  }

  Contact3D ring(const Particles3D& p, std::size_t i, const RevolvedProfile& w,
                 std::size_t k) const {
    const Vec2 n = w.node(k);
    return dem::contact_ring(spheroid(p, i), dem::RingEdge{n.x, n.y}, options_);
  }

  static double width_across(const Particles3D& p, std::size_t i, Vec3 dir) {
    return dem::projected_length(spheroid(p, i), dir);  // [4.24]
  }

  dem::SpheroidPairMethod method() const { return method_; }
  const dem::GeometryOptions& options() const { return options_; }

 private:
  dem::SpheroidPairMethod method_ = dem::SpheroidPairMethod::kPerramWertheim;
  dem::GeometryOptions options_;
};

using SpheroidKernel = BasicSpheroidKernel<dem::SpheroidPretest::kCapsule>;
using SpheroidKernelCentreLine = BasicSpheroidKernel<dem::SpheroidPretest::kCentreLine>;

}  // namespace mushy::dem3d
