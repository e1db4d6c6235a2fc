#pragma once
// Ellipse-ellipse contact geometry, two methods returning the same record.
//
// Neither method does a broad phase: call bounding_circles_overlap() first. Both return a
// signed overlap (negative = gap) also for separated pairs, so callers can watch a gap close.
#include "dem_service/shapes/2d/contact2d.h"
#include "dem_service/shapes/2d/ellipse.h"

namespace mushy::dem {

// The thesis's common-normal method [2.3]: alternating normals with Newton-Raphson on the
// eccentric anomaly θ. In an ellipse's frame (semi-axes αr, r) the normal at (αr cosθ, r sinθ)
// passes through (p, q) iff  α p sinθ − q cosθ − (α² − 1) r sinθ cosθ = 0.
// From a point A on i's major axis: the normal of j through A (foot B on j), the normal of i
// through B, whose crossing with i's major axis is the next A; stop when the two normal lines
// coincide (angle between n_i and −n_j below tolerance).
// δ = (X_i − X_j)·n with X_i on i (outward normal n) and X_j on j (outward normal −n).
// Each foot is the root of [2.3] nearest the previous one that faces the other body (bracketed
// Newton); with opt.secant_acceleration (default) the next A comes from a secant step on the
// sweep's residual, since the plain alternation converges only linearly.
// warm_theta (may be null): in, θ on i from this pair's last contact (NaN = cold start from the
// best of seven normals around c_j − c_i); out, the converged θ (NaN after a failure).
// converged = false when the iteration ran out of iterations, no facing foot exists, or it ended
// on a stationary normal that does not maximise the separation (n·r < 0 or δ >= ρ_i + ρ_j);
// expect that at deep overlaps (δ > ~0.1 b), where contact_perram_wertheim is the fallback.
Contact2D contact_common_normal(const Ellipse& i, const Ellipse& j, const GeometryOptions& opt,
                                double* warm_theta);

// Perram–Wertheim: F(λ) = λ(1−λ) rᵀ[(1−λ)A_i⁻¹ + λA_j⁻¹]⁻¹ r, r = c_j − c_i, maximised on
// [0, 1] (F is concave) by bracketed Newton with bisection fallback. The normal is the
// ellipses' common gradient at the PW contact point, ∝ [(1−λ)A_i⁻¹ + λA_j⁻¹]⁻¹ r; the overlap
// along it is δ = h_i(n) + h_j(−n) − r·n, so δ is never below the common-normal overlap and
// exceeds it by O(δ²). point = midpoint of the two support points.
// warm_lambda (may be null): in, λ from the last contact (NaN = cold); out, the maximiser.
Contact2D contact_perram_wertheim(const Ellipse& i, const Ellipse& j, const GeometryOptions& opt,
                                  double* warm_lambda);

}  // namespace mushy::dem
