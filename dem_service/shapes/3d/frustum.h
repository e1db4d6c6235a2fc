#pragma once
// An axisymmetric wall: the surface of revolution about the world z axis of a meridian segment
// (r0, z0)–(r1, z1) ("frustum": a cone, cylinder or flat annulus), and the circle ("ring edge")
// that a profile vertex sweeps. A revolved cavity profile is a list of these. Points of the
// meridian half-plane are Vec2{r, z}, r >= 0.
#include <algorithm>
#include <cmath>

#include "dem_service/shapes/3d/contact3d.h"
#include "dem_service/shapes/3d/spheroid.h"
#include "support/vec2.h"

namespace mushy::dem {

// The grain side is the side the meridian normal `inward` (perpendicular to p1 − p0, any
// length) points to: for a cavity's side wall r = R, inward = (−1, 0); for its bottom z = 0,
// inward = (0, 1). Constructed through make_frustum, which checks and normalises.
struct FrustumSegment {
  Vec2 p0, p1;  // (r, z) end points, r >= 0, distinct
  Vec2 inward;  // unit, perpendicular to p1 − p0
};
// Throws std::invalid_argument unless the points are finite with r >= 0, distinct, and inward is
// a finite non-zero vector perpendicular to p1 − p0 (within 1e-6 relative).
FrustumSegment make_frustum(Vec2 p0, Vec2 p1, Vec2 inward);

// A circle of radius r (>= 0) at height z about the z axis: a reflex (convex-toward-the-grain)
// vertex of the revolved profile.
struct RingEdge {
  double r = 0.0;
  double z = 0.0;
};
// Throws std::invalid_argument unless r >= 0 and both are finite.
RingEdge make_ring(double r, double z);

// 3D unit vector of the meridian direction m = (m_r, m_z) at azimuth ψ.
inline Vec3 meridian_vector(Vec2 m, double psi) {
  return {m.x * std::cos(psi), m.x * std::sin(psi), m.y};
}

// Sphere vs frustum, exact: the nearest point of a surface of revolution lies in the meridian
// half-plane of the point, so the contact is the 2D segment contact there. As in 2D, the record
// is empty (touching = false, overlap = 0) unless the centre projects inside [p0, p1]; corners
// are ring edges. Body 1 is the wall (normal from the wall into the grain). One contact per
// segment: a grain straddling the axis of a cone that reaches the axis can also touch the part
// of the cone across the axis, which is not reported.
Contact3D contact_frustum(const Sphere& s, const FrustumSegment& f);

// Sphere vs ring edge, exact: the nearest ring point is at the centre's azimuth;
// δ = R − |c − q|, normal from q toward the centre (a centre exactly on the ring takes +z).
Contact3D contact_ring(const Sphere& s, const RingEdge& ring);

// Spheroid vs frustum. The penetration of a grain point x is its distance beyond the generator
// line in x's meridian half-plane, f(x) = −((ρ(x), z(x)) − p0)·inward; ∇f = −n(ψ(x)) with
// n(ψ) = meridian_vector(inward, ψ), so the deepest point is a fixed point of
// ψ <- azimuth(support_point(s, −n(ψ))): the plane tangent to the frustum along the generator at
// ψ (the surface is ruled, so that plane touches it along the whole generator), iterated with the
// spheroid's support point from the centre's azimuth. At the fixed point δ is exact (to the
// azimuth tolerance, opt.tolerance): the plane's depth there equals the frustum's. The map
// contracts by about (grain size)/(distance to the axis), so it converges in a few steps in a
// cavity much wider than the grains; converged = false after opt.max_iterations. With the grain
// inside a cavity (inward.x < 0) f is convex and a grain spanning a good part of the cavity can
// touch it in two places; this finds the one nearer the centre's azimuth. Empty record when the
// deepest point projects outside [p0, p1]. point = X + δ/2 n.
Contact3D contact_frustum(const Spheroid& s, const FrustumSegment& f, const GeometryOptions& opt);

// Cheap upper bound of that penetration, max of f over the spheroid, for the wall pre-test
// (bound ≤ 0 proves contact_frustum(s, f, ·) not touching). With the grain on the concave side
// (inward.x ≤ 0, a cavity wall) f is convex and 1-Lipschitz, so over the axis capsule of
// capsule_bound.h it is at most max(f(axis end 0), f(axis end 1)) + b; otherwise (inward.x > 0,
// a core) f(centre) + bounding radius.
inline double frustum_depth_bound(const Spheroid& s, const FrustumSegment& f) {
  auto depth = [&](Vec3 x) {
    return -(std::sqrt(x.x * x.x + x.y * x.y) - f.p0.x) * f.inward.x - (x.z - f.p0.y) * f.inward.y;
  };
  if (f.inward.x > 0.0) return depth(s.centre) + std::max(s.a, s.b);
  const Vec3 h = std::max(s.a - s.b, 0.0) * axis(s);
  return std::max(depth(s.centre + h), depth(s.centre - h)) + s.b;
}

// Spheroid vs ring edge: the ring point q(ψ) of greatest depth inside the spheroid (signed
// distance by closest_surface_point), maximised over ψ by a 16-point scan of the arc within the
// bounding sphere and golden-section refinement (to opt.tolerance in ψ, capped at 200
// iterations); δ = −signed distance, normal = −outward normal at the nearest surface point,
// point = midpoint. The depth along a short arc is concave (the signed distance to a convex
// body is convex along a line), so the refinement finds the maximum when the ring is much
// larger than the grain.
Contact3D contact_ring(const Spheroid& s, const RingEdge& ring, const GeometryOptions& opt);

}  // namespace mushy::dem
