#pragma once
// Spheroid-spheroid contact geometry: two methods returning the same record, and the pair
// routine the engine calls (separating pre-test, chosen method, fallback, failure counts).
//
// The two methods do no broad phase (call bounding_spheres_overlap() or prove_apart() first) and
// return a signed overlap (negative = gap) also for separated pairs.
#include <cstdint>

#include "dem_service/shapes/3d/contact3d.h"
#include "dem_service/shapes/3d/spheroid.h"

namespace mushy::dem {

// The thesis's alternating normals [4.9–4.15]. Every surface normal of a spheroid crosses its
// symmetry axis (at the point B of axis_point()), so the state of the alternation is one scalar,
// the position s of B_i on i's axis: from B_i, the foot A_j on j of the normal through B_i and
// its axis point B_j; from B_j, the foot A_i on i and the next B_i. The normal through a point
// lies in the meridian plane containing it (the thesis's analytic φ); within that plane the
// foot is the nearest point of an ellipse, solved by Newton on Eberly's equation (one bracketed
// root) instead of the θ equation [4.11] (up to four roots). Stop when the two normals are
// antiparallel within opt.tolerance (radians): the normal lines then share B_j and coincide.
// δ = (A_i − A_j)·n, equal to [4.15] |A_iB_i| + |A_jB_j| − |B_iB_j| at convergence.
// With opt.secant_acceleration the next s comes from a secant step on the residual s' − s
// (the plain alternation converges linearly).
// warm_s (may be null): in, s / a_i from this pair's last contact (NaN = cold: start from the
// better of r̂ and an approximate Perram–Wertheim normal); out, the converged value (NaN after a
// failure). converged = false when the iteration ran out, or ended on a normal that is not the
// separation's maximum: n·r < 0, or δ >= min_curvature_radius(i) + min_curvature_radius(j)
// (a sufficient bound; expect failures at deep overlaps, where Perram–Wertheim is the fallback).
Contact3D contact_common_normal(const Spheroid& i, const Spheroid& j, const GeometryOptions& opt,
                                double* warm_s);

// Perram–Wertheim: F(λ) = λ(1−λ) rᵀ C(λ)⁻¹ r, C(λ) = (1−λ) M_i⁻¹ + λ M_j⁻¹, r = c_j − c_i,
// maximised over λ in (0, 1) (F is concave) by Newton safeguarded by bisection on the sign of
// F'. For spheroids C = β I + d_i e_i e_iᵀ + d_j e_j e_jᵀ, so C⁻¹v needs only a 2x2 solve.
// μ = √F(λ*) is the factor by which both bodies, scaled about their centres, just touch, with
// the common normal n ∝ C⁻¹ r; touching scaled bodies satisfy r·n = μ (h_i(n) + h_j(−n)), so
// the overlap along n is δ = h_i(n) + h_j(−n) − r·n = (1 − μ)(h_i(n) + h_j(−n)): exact on the
// symmetric configurations, and never below the common-normal overlap otherwise (the latter
// minimises h_i + h_j − r·n over n), exceeding it by O(δ²). point = midpoint of the support
// points. warm_lambda (may be null): in, λ from the last contact (NaN = cold: λ0 = h_i(r̂) /
// (h_i(r̂) + h_j(r̂)), exact for spheres); out, the maximiser.
Contact3D contact_perram_wertheim(const Spheroid& i, const Spheroid& j, const GeometryOptions& opt,
                                  double* warm_lambda);

// F(λ) itself (for tests and diagnostics); F(λ*) < 1 iff the spheroids overlap.
double perram_wertheim_function(const Spheroid& i, const Spheroid& j, double lambda);

enum class SpheroidPairMethod { kCommonNormal, kPerramWertheim };

struct SpheroidPairCounters {
  std::uint64_t evaluations = 0;
  std::uint64_t separated = 0;          // proved apart by the pre-test, no iteration
  std::uint64_t failures = 0;           // the chosen method did not converge (common normal: the
                                        // Perram–Wertheim fallback was used)
  std::uint64_t fallback_failures = 0;  // the fallback did not converge either
};

// The exact separation pre-tests run before the iterative method.
// kCentreLine: the separating plane along u = r̂ only (the original pre-test).
// kCapsule: the centre-line plane, then prove_apart() of capsule_bound.h (axis-capsule
//   distance, then the separating plane along the capsules' closest-point direction). The warm
//   start is kept only while the pair touches (*warm = NaN after a proof or a non-touching
//   result, as the engine does past the bounding spheres), and a pair that touched at its last
//   evaluation (finite *warm) skips the capsule test: it most likely still touches, so the test
//   would be wasted (exactness is unaffected: a test is skipped, never trusted wrongly).
enum class SpheroidPretest { kCentreLine, kCapsule };

// What the engine calls for a listed pair. Separating tests first (pretest): a positive gap
// proves the pair apart (record: overlap = −gap, a lower bound of the distance rather than the
// method's signed overlap, the normal it was proved along, not touching; counted in
// count.separated). Otherwise the chosen method; a common-normal failure is counted and the
// pair is redone by Perram–Wertheim from a cold start (and *warm reset to NaN). warm may be
// null.
Contact3D contact_spheroid_pair(const Spheroid& i, const Spheroid& j, SpheroidPairMethod method,
                                const GeometryOptions& opt, double* warm,
                                SpheroidPairCounters& count,
                                SpheroidPretest pretest = SpheroidPretest::kCapsule);

}  // namespace mushy::dem
