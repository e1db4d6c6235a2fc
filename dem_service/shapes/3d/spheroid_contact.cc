#include "dem_service/shapes/3d/spheroid_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem_service/shapes/3d/capsule_bound.h"
#include "dem_service/shapes/3d/internal/body.h"
#include "dem_service/shapes/contact_records.h"
#include "dem_service/shapes/pw_newton.h"

namespace mushy::dem {
namespace {

using internal::Body;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Contact3D make_record(Vec3 n, Vec3 xi, Vec3 xj) {
  return internal::record_from_points<Contact3D>(n, xi, xj);
}

// Coincident centres: r prefers no direction; take the candidate with the least overlap.
Contact3D coincident_centres(const Body& i, const Body& j) {
  const Vec3 ex = cross(i.e, j.e);
  const Vec3 candidates[5] = {any_perpendicular(i.e), any_perpendicular(j.e), i.e, j.e,
                              norm2(ex) > 1e-12 ? normalized(ex) : i.e};
  const Vec3 best = internal::least_overlap_normal(
      candidates, [&](Vec3 n) { return i.support(n) + j.support(n); });
  return make_record(best, i.support_point(best), j.support_point(-best));
}

// C(λ) = (1−λ) M_i⁻¹ + λ M_j⁻¹ = β I + d_i e_i e_iᵀ + d_j e_j e_jᵀ and its inverse: x = C⁻¹v
// from p = e_i·x, q = e_j·x, which solve a 2x2 system (the closed-form inverse for spheroids).
struct Pencil {
  const Body& i;
  const Body& j;
  double cij;  // e_i·e_j

  Pencil(const Body& bi, const Body& bj) : i(bi), j(bj), cij(dot(bi.e, bj.e)) {}

  Vec3 solve(double lambda, Vec3 v) const { return solve(lambda, v, dot(i.e, v), dot(j.e, v)); }
  // With vi = e_i·v and vj = e_j·v given (constant for v = r across the iteration).
  Vec3 solve(double lambda, Vec3 v, double vi, double vj) const {
    const double beta = (1.0 - lambda) * i.b2 + lambda * j.b2;
    const double di = (1.0 - lambda) * i.d, dj = lambda * j.d;
    const double m00 = beta + di, m01 = dj * cij, m10 = di * cij, m11 = beta + dj;
    const double inv_det = 1.0 / (m00 * m11 - m01 * m10);
    const double p = (m11 * vi - m01 * vj) * inv_det, q = (m00 * vj - m10 * vi) * inv_det;
    return (v - (di * p) * i.e - (dj * q) * j.e) * (1.0 / beta);
  }
  // dC/dλ v = M_j⁻¹ v − M_i⁻¹ v.
  Vec3 derivative(Vec3 v) const { return j.inverse_shape(v) - i.inverse_shape(v); }
};

double initial_lambda(const Body& i, const Body& j, Vec3 r) {
  const double hi = i.support(r), hj = j.support(r);
  return hi / (hi + hj);
}

// Separation D(n) = r·n − h_i(n) − h_j(−n) (= −overlap along n); the common normal maximises it.
double separation(const Body& i, const Body& j, Vec3 r, Vec3 n) {
  return dot(r, n) - i.support(n) - j.support(n);
}

}  // namespace

Contact3D contact_common_normal(const Spheroid& si, const Spheroid& sj, const GeometryOptions& opt,
                                double* warm_s) {
  const Body i(si), j(sj);
  const Vec3 r = j.c - i.c;
  if (norm2(r) == 0.0) {
    if (warm_s) *warm_s = kNaN;
    return coincident_centres(i, j);
  }
  // Start: s of the axis point B_i, from the warm value or from the cold normal's A_i.
  double s;
  if (warm_s && std::isfinite(*warm_s)) {
    s = *warm_s * i.a;
  } else {
    const Vec3 u = normalized(r);
    const Vec3 n_pw = normalized(Pencil(i, j).solve(initial_lambda(i, j, r), r));
    const Vec3 n0 = separation(i, j, r, n_pw) > separation(i, j, r, u) ? n_pw : u;
    s = i.kappa * dot(i.support_point(n0) - i.c, i.e);
  }
  double t_i = kNaN, t_j = kNaN;  // Lagrange multipliers of the two feet, warm across sweeps
  Vec3 a_i = i.c, a_j = j.c, n_i{}, n_j{};
  double prev_s = 0.0, prev_res = 0.0;
  bool ok = false;
  int it = 0;
  while (it < opt.max_iterations) {
    ++it;
    const Vec3 b_i = i.c + s * i.e;
    a_j = internal::nearest_point(j, b_i, &t_j);  // foot on j of the normal through B_i
    const Vec3 b_j = j.axis_point(a_j);
    a_i = internal::nearest_point(i, b_j, &t_i);  // foot on i of the normal through B_j
    n_i = i.normal_at(a_i);
    n_j = j.normal_at(a_j);
    // Angle between the normal lines: |n_i × n_j| with the two normals antiparallel.
    if (dot(n_i, n_j) < 0.0 && norm(cross(n_i, n_j)) < opt.tolerance) {
      ok = true;
      break;
    }
    const double s_next = i.kappa * dot(a_i - i.c, i.e);
    const double res = s_next - s;
    double next = s_next;
    if (opt.secant_acceleration && it > 1 && s != prev_s) {
      // The sweep map contracts, so the residual's slope lies in (−2, 0) when the estimate is
      // sound.
      const double slope = (res - prev_res) / (s - prev_s);
      if (slope < -1e-3 && slope > -2.0) next = s - res / slope;
    }
    prev_s = s;
    prev_res = res;
    s = next;
  }
  Contact3D c = make_record(n_i, a_i, a_j);
  // The physical common normal maximises D(n): n·r >= 0 and the Hessian δ I − R_i − R_j < 0 on
  // the tangent plane (R the radii-of-curvature tensors), which holds if δ is below the sum of
  // the smallest radii of curvature.
  c.converged =
      ok && dot(n_i, r) >= 0.0 && c.overlap < min_curvature_radius(si) + min_curvature_radius(sj);
  c.iterations = it;
  if (warm_s) *warm_s = c.converged ? s / i.a : kNaN;
  return c;
}

double perram_wertheim_function(const Spheroid& si, const Spheroid& sj, double lambda) {
  const Body i(si), j(sj);
  const Vec3 r = j.c - i.c;
  return lambda * (1.0 - lambda) * dot(r, Pencil(i, j).solve(lambda, r));
}

Contact3D contact_perram_wertheim(const Spheroid& si, const Spheroid& sj,
                                  const GeometryOptions& opt, double* warm_lambda) {
  const Body i(si), j(sj);
  const Vec3 r = j.c - i.c;
  if (norm2(r) == 0.0) {
    if (warm_lambda) *warm_lambda = kNaN;
    return coincident_centres(i, j);
  }
  const Pencil pencil(i, j);
  const double ri = dot(i.e, r), rj = dot(j.e, r);
  Vec3 x{};  // C(λ)⁻¹ r at the last evaluated λ
  const double lambda0 = usable_warm_lambda(warm_lambda) ? *warm_lambda : initial_lambda(i, j, r);
  const PwNewtonResult pw = maximise_perram_wertheim(lambda0, opt, [&](double lambda) {
    x = pencil.solve(lambda, r, ri, rj);
    const Vec3 dx = pencil.derivative(x);  // C' C⁻¹ r
    return PwPencilValues{dot(r, x), -dot(x, dx), 2.0 * dot(dx, pencil.solve(lambda, dx))};
  });
  // An accepted Newton step keeps the normal of the last evaluation (within the tolerance of
  // the maximiser's); after a bracket step the normal is taken at the final λ.
  if (!pw.newton_accepted) x = pencil.solve(pw.lambda, r, ri, rj);
  const Vec3 n = normalized(x);
  Contact3D rec = make_record(n, i.support_point(n), j.support_point(-n));
  rec.converged = pw.converged;
  rec.iterations = pw.iterations;
  if (warm_lambda) *warm_lambda = pw.lambda;
  return rec;
}

Contact3D contact_spheroid_pair(const Spheroid& i, const Spheroid& j, SpheroidPairMethod method,
                                const GeometryOptions& opt, double* warm,
                                SpheroidPairCounters& count, SpheroidPretest pretest) {
  ++count.evaluations;
  // The centre-line plane first: it is the cheaper test and proves most separated pairs of a
  // bed; the capsule test then catches most of the rest (contact3d_bench's near set).
  const Vec3 r = j.centre - i.centre;
  const double d = norm(r);
  if (d > 0.0) {
    const Vec3 u = r / d;
    const double gap = d - support(i, u) - support(j, u);
    if (gap > 0.0) {
      ++count.separated;
      if (warm && pretest == SpheroidPretest::kCapsule) *warm = kNaN;
      Contact3D c;
      c.overlap = -gap;
      c.normal = u;
      c.point = 0.5 * (i.centre + support(i, u) * u + j.centre - support(j, u) * u);
      return c;
    }
  }
  // A finite warm start means the pair touched at its last evaluation (kCapsule clears it
  // otherwise, below): it most likely still does, so the capsule test would be wasted.
  const bool touched = warm && std::isfinite(*warm);
  if (pretest == SpheroidPretest::kCapsule && !touched) {
    const SeparationProof proof = prove_apart(i, j);
    if (proof.apart) {
      ++count.separated;
      if (warm) *warm = kNaN;
      Contact3D c;
      c.overlap = -proof.gap;
      c.normal = proof.normal;
      c.point = 0.5 * (support_point(i, proof.normal) + support_point(j, -proof.normal));
      return c;
    }
  }
  double scratch = kNaN;
  if (!warm) warm = &scratch;
  Contact3D c;
  if (method == SpheroidPairMethod::kCommonNormal) {
    c = contact_common_normal(i, j, opt, warm);
    if (!c.converged) {
      ++count.failures;
      double lambda = kNaN;
      c = contact_perram_wertheim(i, j, opt, &lambda);
      if (!c.converged) ++count.fallback_failures;
      *warm = kNaN;
    }
  } else {
    c = contact_perram_wertheim(i, j, opt, warm);
    if (!c.converged) ++count.failures;
  }
  if (pretest == SpheroidPretest::kCapsule && !c.touching) *warm = kNaN;
  return c;
}

}  // namespace mushy::dem
