#include "dem_service/shapes/2d/ellipse_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem_service/shapes/contact_records.h"
#include "dem_service/shapes/pw_newton.h"

namespace mushy::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_angle(double t) {
  return std::remainder(t, 2.0 * kPi);
}

Contact2D make_record(Vec2 n, Vec2 xi, Vec2 xj) {
  return internal::record_from_points<Contact2D>(n, xi, xj);
}

// Coincident centres: no direction is preferred by r; take the candidate axis with the least
// overlap (the cheapest way out).
Contact2D coincident_centres(const Ellipse& i, const Ellipse& j) {
  const Vec2 e1i = major_axis(i), e1j = major_axis(j);
  const Vec2 candidates[4] = {perp(e1i), perp(e1j), e1i, e1j};
  const Vec2 best = internal::least_overlap_normal(
      candidates, [&](Vec2 n) { return support(i, n) + support(j, n); });
  return make_record(best, support_point(i, best), support_point(j, -best));
}

// Newton-Raphson on [2.3] in e's frame: θ such that the normal at (a cosθ, b sinθ) passes
// through the local point (p, q). Written with a = αr, b = r:
//   f(θ)  = a p sinθ − b q cosθ − (a² − b²) sinθ cosθ   (= r·[2.3])
//   f'(θ) = a p cosθ + b q sinθ − (a² − b²) cos2θ
// f is half the θ-derivative of the squared distance to (p, q), so its roots are the feet of
// the normals through (p, q) (two or four).
struct NormalEquation {
  double ap, bq, c2;
  double f(double t) const {
    const double s = std::sin(t), c = std::cos(t);
    return ap * s - bq * c - c2 * s * c;
  }
};

constexpr double kBracketStep = kPi / 16.0;  // f has at most four roots on the circle

// Newton kept inside the bracket [lo, hi] (either order) with f(lo) = flo; bisection when a
// step would leave it.
double polish_root(const NormalEquation& eq, double lo, double hi, double flo, double scale,
                   const GeometryOptions& opt) {
  double t = 0.5 * (lo + hi);
  for (int it = 0; it < opt.max_iterations; ++it) {
    const double s = std::sin(t), c = std::cos(t);
    const double f = eq.ap * s - eq.bq * c - eq.c2 * s * c;
    const double df = eq.ap * c + eq.bq * s - eq.c2 * (c * c - s * s);
    if (std::abs(f) <= 1e-15 * scale) break;
    if ((f > 0.0) == (flo > 0.0)) {
      lo = t;
      flo = f;
    } else {
      hi = t;
    }
    double next = t - f / df;
    if (!(std::min(lo, hi) < next && next < std::max(lo, hi))) next = 0.5 * (lo + hi);
    const double step = next - t;
    t = next;
    if (std::abs(step) < opt.tolerance) break;
  }
  return t;
}

// The foot on e of the normal through the world point x whose outward normal faces the other
// body: negative component along `away` (the other body's current outward normal) and positive
// along `toward` (from e's centre to the other's; the physical common normal maximises the
// separation r·n − h_i(n) − h_j(−n), which forces n·r >= 0); and when x is outside e, on the
// side of e that x sees. Plain Newton from a
// start where f' has the wrong sign runs off to a far root or cycles, so the roots are
// bracketed by stepping outward from the start *theta, nearest first, and the first facing
// one is taken. Returns false if none faces.
bool facing_foot(const Ellipse& e, Vec2 x, Vec2 away, Vec2 toward, const GeometryOptions& opt,
                 double* theta) {
  const Vec2 pq = to_local(major_axis(e), x - e.centre);
  const NormalEquation eq{e.a * pq.x, e.b * pq.y, e.a * e.a - e.b * e.b};
  const double scale = std::abs(eq.ap) + std::abs(eq.bq) + eq.c2;
  const double t0 = *theta;
  const double f0 = eq.f(t0);
  const bool outside = !contains(e, x);
  auto accept = [&](double t) {
    const Vec2 n = normal_at(e, t);
    if (dot(n, away) >= 0.0 || dot(n, toward) <= 0.0) return false;
    // Seen from outside, the foot is on the near side: its normal points at x.
    if (outside && dot(n, x - point_at(e, t)) <= 0.0) return false;
    *theta = wrap_angle(t);
    return true;
  };
  if (std::abs(f0) <= 1e-15 * scale && accept(t0)) return true;
  // Fast path: from a good start (a warm start, or late in the alternation) plain Newton lands
  // on the nearest root in a few steps; it is kept only if that root faces the other body.
  {
    double t = t0;
    for (int it = 0; it < 8; ++it) {
      const double s = std::sin(t), c = std::cos(t);
      const double f = eq.ap * s - eq.bq * c - eq.c2 * s * c;
      const double df = eq.ap * c + eq.bq * s - eq.c2 * (c * c - s * s);
      if (!(std::abs(df) > 0.0)) break;
      const double step = f / df;
      t -= step;
      // Leaving the start's neighbourhood (where another root may be nearer): bracket instead.
      if (std::abs(t - t0) > 0.25 * kBracketStep) break;
      if (std::abs(step) < opt.tolerance) {
        if (accept(t)) return true;
        break;
      }
    }
  }
  double f_right = f0, f_left = f0;
  for (int k = 1; k <= 16; ++k) {
    const double tr = t0 + k * kBracketStep, fr = eq.f(tr);
    if ((fr > 0.0) != (f_right > 0.0) &&
        accept(polish_root(eq, tr - kBracketStep, tr, f_right, scale, opt))) {
      return true;
    }
    const double tl = t0 - k * kBracketStep, fl = eq.f(tl);
    if ((fl > 0.0) != (f_left > 0.0) &&
        accept(polish_root(eq, tl + kBracketStep, tl, f_left, scale, opt))) {
      return true;
    }
    f_right = fr;
    f_left = fl;
  }
  return false;
}

// Radius of curvature at eccentric anomaly θ: (a² sin²θ + b² cos²θ)^{3/2} / (a b).
double curvature_radius(const Ellipse& e, double theta) {
  const double s = std::sin(theta), c = std::cos(theta);
  const double q = e.a * e.a * s * s + e.b * e.b * c * c;
  return q * std::sqrt(q) / (e.a * e.b);
}

// Cold start: the best of a few normals around r by the separation D(n) = r·n − h_i(n) − h_j(−n),
// whose maximiser is the physical common normal (the point of i facing j alone can start the
// alternation in the basin of a wrong root when the ellipses are elongated).
Vec2 cold_normal(const Ellipse& i, const Ellipse& j) {
  const Vec2 r = j.centre - i.centre;
  const Vec2 u = normalized(r);
  Vec2 best = u;
  double best_d = -std::numeric_limits<double>::infinity();
  for (int k = -3; k <= 3; ++k) {
    const Vec2 n = rotate(u, k * (kPi / 8.0));
    const double d = dot(r, n) - support(i, n) - support(j, -n);
    if (d > best_d) {
      best_d = d;
      best = n;
    }
  }
  return best;
}

}  // namespace

Contact2D contact_common_normal(const Ellipse& i, const Ellipse& j, const GeometryOptions& opt,
                                double* warm_theta) {
  const Vec2 r = j.centre - i.centre;
  if (norm2(r) == 0.0) {
    if (warm_theta) *warm_theta = std::numeric_limits<double>::quiet_NaN();
    return coincident_centres(i, j);
  }
  const Vec2 e1i = major_axis(i);
  // Every normal of i crosses its major axis at local x = (a² − b²)/a · cosθ.
  const double ecc_i = (i.a * i.a - i.b * i.b) / i.a;

  // θ_i in, one alternation sweep, θ_i out: a fixed-point map g. It contracts, but slowly
  // (factor up to ~0.8 when flat sides meet), so by default the next θ_i comes from a secant
  // step on the residual g(θ) − θ; the thesis's stopping rule (Δθ) is unchanged.
  double theta_in =
      (warm_theta && std::isfinite(*warm_theta)) ? *warm_theta : theta_facing(i, cold_normal(i, j));
  double theta_i = theta_in, theta_j = 0.0;
  Vec2 n_i = normal_at(i, theta_in);
  double prev_in = 0.0, prev_res = 0.0;
  bool ok = false;
  int it = 0;
  while (it < opt.max_iterations) {
    ++it;
    const Vec2 a_pt = i.centre + (ecc_i * std::cos(theta_in)) * e1i;
    // Normal of j through A: its foot B must face i. Start from the point of j facing i.
    theta_j = theta_facing(j, -n_i);
    if (!facing_foot(j, a_pt, n_i, -r, opt, &theta_j)) break;
    const Vec2 n_j = normal_at(j, theta_j);
    const Vec2 b_pt = point_at(j, theta_j);
    // Normal of i through B: its foot must face j.
    theta_i = theta_in;
    if (!facing_foot(i, b_pt, n_j, r, opt, &theta_i)) break;
    n_i = normal_at(i, theta_i);
    // Angle between the two normal lines (n_i against −n_j).
    const double dtheta = std::atan2(cross(n_i, -n_j), dot(n_i, -n_j));
    if (std::abs(dtheta) < opt.tolerance) {
      ok = true;
      break;
    }
    const double res = wrap_angle(theta_i - theta_in);
    double next = theta_i;
    if (opt.secant_acceleration && it > 1) {
      // Slope of the residual; g contracts, so it lies in (−2, 0) when the estimate is sound.
      const double slope = (res - prev_res) / wrap_angle(theta_in - prev_in);
      if (slope < -1e-3 && slope > -2.0) next = theta_in - res / slope;
    }
    prev_in = theta_in;
    prev_res = res;
    theta_in = wrap_angle(next);
    n_i = normal_at(i, theta_in);
  }
  n_i = normal_at(i, theta_i);  // (after a failure, theta_in may have been extrapolated)
  const Vec2 x_i = point_at(i, theta_i);
  // X_j: the foot on j from the last sweep, which lies on the normal of i through X_i.
  Contact2D c = make_record(n_i, x_i, point_at(j, theta_j));
  // The physical common normal maximises the separation D(n) = r·n − h_i(n) − h_j(−n): so
  // n·r >= 0, and D'' = δ − (ρ_i + ρ_j) < 0 (ρ the radii of curvature at the two feet).
  c.converged = ok && dot(n_i, r) >= 0.0 &&
                c.overlap < curvature_radius(i, theta_i) + curvature_radius(j, theta_j);
  c.iterations = it;
  if (warm_theta) {
    *warm_theta = c.converged ? theta_i : std::numeric_limits<double>::quiet_NaN();
  }
  return c;
}

namespace {

// A symmetric 2x2 matrix [xx xy; xy yy].
struct Sym2 {
  double xx, xy, yy;
};

// A⁻¹ = R diag(a², b²) Rᵀ for the shape matrix A of e (xᵀA x = 1 on the boundary).
Sym2 inverse_shape(const Ellipse& e) {
  const double c = std::cos(e.angle), s = std::sin(e.angle);
  const double a2 = e.a * e.a, b2 = e.b * e.b;
  return {a2 * c * c + b2 * s * s, (a2 - b2) * c * s, a2 * s * s + b2 * c * c};
}

Vec2 mul(const Sym2& m, Vec2 v) {
  return {m.xx * v.x + m.xy * v.y, m.xy * v.x + m.yy * v.y};
}

// m⁻¹ v in closed form (m is SPD here).
Vec2 solve(const Sym2& m, Vec2 v) {
  const double det = m.xx * m.yy - m.xy * m.xy;
  return Vec2{m.yy * v.x - m.xy * v.y, m.xx * v.y - m.xy * v.x} / det;
}

// C(λ) = (1−λ) A_i⁻¹ + λ A_j⁻¹.
Sym2 pencil(const Sym2& mi, const Sym2& mj, double lambda) {
  return {(1.0 - lambda) * mi.xx + lambda * mj.xx, (1.0 - lambda) * mi.xy + lambda * mj.xy,
          (1.0 - lambda) * mi.yy + lambda * mj.yy};
}

// Cold start, exact for discs: λ* = R_i / (R_i + R_j).
double cold_lambda(const Ellipse& i, const Ellipse& j, Vec2 r) {
  const double hi_r = support(i, r), hj_r = support(j, r);
  return hi_r / (hi_r + hj_r);
}

}  // namespace

Contact2D contact_perram_wertheim(const Ellipse& i, const Ellipse& j, const GeometryOptions& opt,
                                  double* warm_lambda) {
  const Vec2 r = j.centre - i.centre;
  if (norm2(r) == 0.0) {
    if (warm_lambda) *warm_lambda = std::numeric_limits<double>::quiet_NaN();
    return coincident_centres(i, j);
  }
  const Sym2 mi = inverse_shape(i), mj = inverse_shape(j);
  const Sym2 d{mj.xx - mi.xx, mj.xy - mi.xy, mj.yy - mi.yy};  // dC/dλ

  const double lambda0 = usable_warm_lambda(warm_lambda) ? *warm_lambda : cold_lambda(i, j, r);
  const PwNewtonResult pw = maximise_perram_wertheim(lambda0, opt, [&](double lambda) {
    const Sym2 c = pencil(mi, mj, lambda);
    const Vec2 s = solve(c, r);  // C⁻¹ r
    const Vec2 ds = mul(d, s);   // D C⁻¹ r
    return PwPencilValues{dot(r, s), -dot(s, ds), 2.0 * dot(ds, solve(c, ds))};
  });
  const Sym2 c = pencil(mi, mj, pw.lambda);
  const Vec2 n = normalized(solve(c, r));
  // (X_i − X_j)·n with the support points equals h_i(n) + h_j(−n) − r·n.
  Contact2D rec = make_record(n, support_point(i, n), support_point(j, -n));
  rec.converged = pw.converged;
  rec.iterations = pw.iterations;
  if (warm_lambda) *warm_lambda = pw.lambda;
  return rec;
}

}  // namespace mushy::dem
