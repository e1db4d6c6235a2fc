#pragma once
// Exact, cheap proofs that two spheroids (or a spheroid and a wall) cannot touch, used before
// the iterative pair geometry. Every spheroid lies inside its axis capsule: the segment of
// half-length max(a − b, 0) along the symmetry axis, swept by a sphere of radius b. (Prolate:
// at axial distance a − b + s, s ∈ [0, b], capsule² − spheroid² of the cross-section radius is
// (a − b)(b − s)/a · (b(a − b + s)/a + s) ≥ 0, and along the cylinder part b ≥ the spheroid's
// radius; oblate: the sphere of radius b = max(a, b).) Two capsules whose axis segments are
// farther apart than b_i + b_j are disjoint, hence so are the spheroids.
#include <algorithm>
#include <cmath>

#include "dem_service/shapes/3d/spheroid.h"

namespace mushy::dem {

struct CapsuleBound {
  Vec3 centre, axis;   // axis unit
  double half_length;  // of the axis segment
  double radius;
};

inline CapsuleBound bounding_capsule(const Spheroid& s) {
  return {s.centre, axis(s), std::max(s.a - s.b, 0.0), s.b};
}

// Closest points centre_i + s e_i, centre_j + t e_j of the segments |s| ≤ h_i, |t| ≤ h_j
// (unit e), by the clamped alternation of Ericson ("Real-Time Collision Detection" 5.1.9): the
// unconstrained s, clamped; the best t for it, clamped; if t was clamped, the best s for that t,
// clamped. Exact for segments (the objective is a convex quadratic on a box); parallel axes
// start from s = 0. Returns the vector from the point on i to the point on j.
inline Vec3 segment_gap(const CapsuleBound& i, const CapsuleBound& j) {
  const Vec3 r = j.centre - i.centre;
  const double c = dot(i.axis, j.axis), d1 = dot(i.axis, r), d2 = dot(j.axis, r);
  const double denom = 1.0 - c * c;
  double s = denom > 1e-12 ? std::clamp((d1 - c * d2) / denom, -i.half_length, i.half_length) : 0.0;
  double t = c * s - d2;
  if (t < -j.half_length || t > j.half_length) {
    t = std::clamp(t, -j.half_length, j.half_length);
    s = std::clamp(d1 + c * t, -i.half_length, i.half_length);
  }
  return r + t * j.axis - s * i.axis;
}

// The pair pre-test's verdict: apart = proved disjoint; gap = a lower bound of their distance
// (> 0 when apart), normal = the direction it was proved along (from i toward j).
struct SeparationProof {
  bool apart = false;
  double gap = 0.0;
  Vec3 normal;
};

// Capsule test, then (when the capsules touch) the separating-plane test along the capsules'
// closest-point direction n: D(n) = r·n − h_i(n) − h_j(n) > 0 proves the pair apart (the slab
// between the support planes is empty); n is close to the common normal when the capsules'
// closest points lie on their cylinder parts. Never rejects a touching pair: both are
// sufficient conditions for disjointness (up to rounding in the last bit at exact tangency).
inline SeparationProof prove_apart(const Spheroid& si, const Spheroid& sj) {
  const CapsuleBound i = bounding_capsule(si), j = bounding_capsule(sj);
  const Vec3 g = segment_gap(i, j);
  const double d2 = norm2(g), reach = i.radius + j.radius;
  SeparationProof p;
  if (d2 > reach * reach) {  // the common case in a loose bed: no square root needed to decide
    const double d = std::sqrt(d2);
    p.apart = true;
    p.gap = d - reach;
    p.normal = g / d;
    return p;
  }
  if (d2 == 0.0) return p;  // axis segments cross: no direction to try
  const Vec3 n = g / std::sqrt(d2);
  // h(n) = sqrt(b² + (a² − b²)(n·e)²) for unit n, with the axes already unpacked.
  const double ci = dot(n, i.axis), cj = dot(n, j.axis);
  const double hi = std::sqrt(si.b * si.b + (si.a * si.a - si.b * si.b) * ci * ci);
  const double hj = std::sqrt(sj.b * sj.b + (sj.a * sj.a - sj.b * sj.b) * cj * cj);
  p.normal = n;
  p.gap = dot(sj.centre - si.centre, n) - hi - hj;
  p.apart = p.gap > 0.0;
  return p;
}

}  // namespace mushy::dem
