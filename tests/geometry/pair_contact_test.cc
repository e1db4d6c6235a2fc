// Ellipse-ellipse contact, both methods: analytic configurations, invariance under rigid motions,
// the disc limit, agreement of the methods, and an independent touching distance.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dem_service/shapes/2d/disc_contact.h"
#include "dem_service/shapes/2d/ellipse_contact.h"
#include "tests/geometry/geometry_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::unit;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum class Method { kCommonNormal, kPerramWertheim };

Contact2D run(Method m, const Ellipse& i, const Ellipse& j, double* warm = nullptr) {
  const GeometryOptions opt;
  double cold = kNaN;
  if (!warm) warm = &cold;
  return m == Method::kCommonNormal ? contact_common_normal(i, j, opt, warm)
                                    : contact_perram_wertheim(i, j, opt, warm);
}

class PairContact : public ::testing::TestWithParam<Method> {};

std::string method_name(const ::testing::TestParamInfo<Method>& info) {
  return info.param == Method::kCommonNormal ? "CommonNormal" : "PerramWertheim";
}

INSTANTIATE_TEST_SUITE_P(Methods, PairContact,
                         ::testing::Values(Method::kCommonNormal, Method::kPerramWertheim),
                         method_name);

void expect_contact(const Contact2D& c, double overlap, Vec2 normal, Vec2 point,
                    double tol = 1e-10) {
  EXPECT_TRUE(c.converged);
  EXPECT_NEAR(c.overlap, overlap, tol);
  EXPECT_NEAR(c.normal.x, normal.x, tol);
  EXPECT_NEAR(c.normal.y, normal.y, tol);
  EXPECT_NEAR(c.point.x, point.x, tol);
  EXPECT_NEAR(c.point.y, point.y, tol);
  EXPECT_EQ(c.touching, overlap > 0.0);
}

// Overlap = sum of the semi-axes facing each other − distance, on the symmetry axis.
TEST_P(PairContact, AlongMajorAxes) {
  // Surface points (2, 0) and (1.7, 0). (δ must stay below the sum of the end radii of
  // curvature, 0.5 + 0.1, or the end-to-end normal stops being the maximising one.)
  const Ellipse i{{0.0, 0.0}, 0.0, 2.0, 1.0}, j{{4.2, 0.0}, 0.0, 2.5, 0.5};
  expect_contact(run(GetParam(), i, j), 0.3, {1.0, 0.0}, {1.85, 0.0});
}

TEST_P(PairContact, AlongMinorAxes) {
  const Ellipse i{{0.0, 0.0}, 0.0, 2.0, 1.0}, j{{0.0, -1.4}, 0.0, 3.0, 0.5};
  expect_contact(run(GetParam(), i, j), 0.1, {0.0, -1.0}, {0.0, -0.95});
}

TEST_P(PairContact, CrossedAtRightAngles) {
  const Ellipse i{{0.0, 0.0}, 0.0, 2.0, 1.0};
  // j upright, touching i's end with its side: a_i + b_j − d.
  const Ellipse j{{2.4, 0.0}, kPi / 2.0, 1.5, 0.5};
  expect_contact(run(GetParam(), i, j), 0.1, {1.0, 0.0}, {1.95, 0.0});
  // j upright above i: b_i + a_j − d.
  const Ellipse k{{0.0, 2.45}, kPi / 2.0, 1.5, 0.5};
  expect_contact(run(GetParam(), i, k), 0.05, {0.0, 1.0}, {0.0, 0.975});
  // Separated: negative overlap, not touching.
  const Ellipse far{{0.0, 2.7}, kPi / 2.0, 1.5, 0.5};
  expect_contact(run(GetParam(), i, far), -0.2, {0.0, 1.0}, {0.0, 1.1});
}

// A rigid motion of the pair leaves δ unchanged and rotates the normal and the point.
TEST_P(PairContact, RigidMotionInvariance) {
  const Ellipse i{{0.2, -0.1}, 0.3, 2.2, 1.0}, j{{2.1, 1.3}, -0.9, 1.7, 0.8};
  const Contact2D c0 = run(GetParam(), i, j);
  ASSERT_TRUE(c0.converged);
  ASSERT_TRUE(c0.touching);
  for (double beta : {0.7, 2.0, -2.6, kPi}) {
    const Vec2 shift{-3.0, 5.5};
    auto move = [&](Ellipse e) {
      e.centre = rotate(e.centre, beta) + shift;
      e.angle += beta;
      return e;
    };
    const Contact2D c = run(GetParam(), move(i), move(j));
    ASSERT_TRUE(c.converged);
    EXPECT_NEAR(c.overlap, c0.overlap, 1e-10);
    const Vec2 n = rotate(c0.normal, beta), p = rotate(c0.point, beta) + shift;
    EXPECT_NEAR(norm(c.normal - n), 0.0, 1e-9);
    EXPECT_NEAR(norm(c.point - p), 0.0, 1e-9);
  }
  // Swapping the bodies flips the normal and keeps δ and the point.
  const Contact2D s = run(GetParam(), j, i);
  EXPECT_NEAR(s.overlap, c0.overlap, 1e-10);
  EXPECT_NEAR(norm(s.normal + c0.normal), 0.0, 1e-9);
  EXPECT_NEAR(norm(s.point - c0.point), 0.0, 1e-9);
}

// α → 1 reproduces the disc record (α = 1 exactly and α = 1 + 1e-7).
TEST_P(PairContact, DiscLimit) {
  for (double eps : {0.0, 1e-7}) {
    for (double phi : {0.0, 0.4, 2.5}) {
      const Disc di{{0.5, 0.2}, 1.0}, dj{{1.9, 1.4}, 0.9};
      const Ellipse i{di.centre, phi, di.r * (1.0 + eps), di.r};
      const Ellipse j{dj.centre, -phi, dj.r * (1.0 + eps), dj.r};
      const Contact2D d = contact_disc_disc(di, dj);
      const Contact2D c = run(GetParam(), i, j);
      ASSERT_TRUE(c.converged);
      const double tol = 1e-9 + 3.0 * eps;
      EXPECT_NEAR(c.overlap, d.overlap, tol);
      EXPECT_NEAR(norm(c.normal - d.normal), 0.0, tol);
      EXPECT_NEAR(norm(c.point - d.point), 0.0, tol);
    }
  }
}

// Both methods against the brute-force maximum of the separation D(ψ) over the normal angle.
TEST_P(PairContact, MatchesBruteForceMinimumOverlap) {
  const Ellipse i{{0.0, 0.0}, 0.25, 2.5, 1.0};
  for (double psi : {0.0, 0.5, 1.2, 2.0, 3.0, 4.4}) {
    Ellipse j{{0.0, 0.0}, 1.0 - psi, 1.8, 0.9};
    const Vec2 u = unit(psi);
    const double dt = testing::touching_distance(i, j, u, 2048);
    j.centre = (dt - 0.01) * u;
    const auto ref = testing::reference_contact(i, j);
    const Contact2D c = run(GetParam(), i, j);
    ASSERT_TRUE(c.converged) << psi;
    if (GetParam() == Method::kCommonNormal) {
      EXPECT_NEAR(c.overlap, ref.overlap, 1e-9) << psi;
    } else {
      // PW's normal is not the common normal: δ_PW >= δ_min, larger by O(δ²).
      EXPECT_GE(c.overlap, ref.overlap - 1e-12) << psi;
      EXPECT_NEAR(c.overlap, ref.overlap, 1e-3) << psi;
    }
    EXPECT_NEAR(norm(c.normal - unit(ref.psi)), 0.0,
                GetParam() == Method::kCommonNormal ? 1e-6 : 0.05);
  }
}

// Independent touching distance: bisection on dense inscribed polygons. At d_touch both methods
// give δ ≈ 0; nearby δ ≈ (d_touch − d) (u·n).
TEST_P(PairContact, TouchingDistanceFromPolygons) {
  const Ellipse i{{1.0, -2.0}, 0.6, 2.4, 1.0};
  for (double psi : {0.1, 0.9, 1.6, 2.8, 4.0, 5.5}) {
    Ellipse j{{0.0, 0.0}, 2.0 * psi, 1.6, 0.6};
    const Vec2 u = unit(psi);
    const double dt = testing::touching_distance(i, j, u);
    j.centre = i.centre + dt * u;
    const Contact2D c0 = run(GetParam(), i, j);
    ASSERT_TRUE(c0.converged) << psi;
    // Inscribed polygons touch slightly late: sagitta (2π a/n)² κ / 8 ~ 1e-6 here.
    EXPECT_NEAR(c0.overlap, 0.0, 2e-5) << psi;
    for (double eps : {-2e-3, 2e-3, 5e-3}) {
      j.centre = i.centre + (dt - eps) * u;
      const Contact2D c = run(GetParam(), i, j);
      ASSERT_TRUE(c.converged);
      EXPECT_NEAR(c.overlap, eps * dot(u, c.normal), 2e-5 + 20.0 * eps * eps) << psi;
    }
  }
}

// The methods agree to O(δ²): δ_PW − δ_CN ≥ 0 and shrinks ~4× when δ halves.
TEST(PairContactAgreement, SecondOrderInOverlap) {
  const Ellipse i{{0.0, 0.0}, 0.4, 2.9, 1.0};
  for (double psi : {0.3, 1.1, 2.2}) {
    Ellipse j{{0.0, 0.0}, -0.7, 2.0, 0.8};
    const Vec2 u = unit(psi);
    const double dt = testing::touching_distance(i, j, u, 2048);
    double prev = 0.0;
    for (double delta : {0.04, 0.02, 0.01, 0.005}) {
      j.centre = (dt - delta) * u;
      const Contact2D cn = run(Method::kCommonNormal, i, j);
      const Contact2D pw = run(Method::kPerramWertheim, i, j);
      ASSERT_TRUE(cn.converged);
      ASSERT_TRUE(pw.converged);
      const double diff = pw.overlap - cn.overlap;
      EXPECT_GE(diff, -1e-12);
      // Stated tolerance: |δ_PW − δ_CN| <= 2 δ² / b_min.
      EXPECT_LE(diff, 2.0 * cn.overlap * cn.overlap / 0.8) << psi << " " << delta;
      if (prev > 1e-12) {
        EXPECT_NEAR(prev / diff, 4.0, 1.0) << psi << " " << delta;
      }
      prev = diff;
    }
  }
}

// Warm starts from the previous step converge in fewer iterations and to the same contact.
TEST(PairContactWarmStart, ReusesLastContact) {
  const Ellipse i{{0.0, 0.0}, 0.2, 2.5, 1.0};
  Ellipse j{{0.0, 0.0}, 1.3, 2.0, 0.7};
  const Vec2 u = unit(0.9);
  const double dt = testing::touching_distance(i, j, u, 2048);
  double theta = kNaN, lambda = kNaN;
  const GeometryOptions opt;
  int warm_cn = 0, cold_cn = 0, warm_pw = 0, cold_pw = 0;
  for (int step = 0; step < 20; ++step) {
    // A slow approach with a little rotation: overlaps from 0.001 to 0.02.
    j.centre = (dt - 0.001 * (step + 1)) * u;
    j.angle += 0.003;
    double cold = kNaN;
    const Contact2D cc = contact_common_normal(i, j, opt, &cold);
    const Contact2D cw = contact_common_normal(i, j, opt, &theta);
    ASSERT_TRUE(cc.converged && cw.converged);
    EXPECT_NEAR(cw.overlap, cc.overlap, 1e-10);
    EXPECT_NEAR(cw.overlap, testing::reference_contact(i, j).overlap, 1e-9);
    EXPECT_TRUE(std::isfinite(theta));
    cold = kNaN;
    const Contact2D pc = contact_perram_wertheim(i, j, opt, &cold);
    const Contact2D pw = contact_perram_wertheim(i, j, opt, &lambda);
    EXPECT_NEAR(pw.overlap, pc.overlap, 1e-10);
    if (step > 0) {
      warm_cn += cw.iterations;
      cold_cn += cc.iterations;
      warm_pw += pw.iterations;
      cold_pw += pc.iterations;
    }
  }
  EXPECT_LE(warm_cn, cold_cn);
  EXPECT_LT(warm_pw, cold_pw);
  std::cout << "iterations over 19 steps: common normal warm " << warm_cn << " / cold " << cold_cn
            << ", PW warm " << warm_pw << " / cold " << cold_pw << "\n";
}

// The thesis's plain alternation (no secant steps) reaches the same contact where it converges.
TEST(PairContactPlainAlternation, SameContactWhenConverged) {
  const Ellipse i{{0.0, 0.0}, 0.0, 2.0, 1.0}, j{{2.1, 1.2}, 2.0, 1.8, 0.9};
  GeometryOptions plain;
  plain.secant_acceleration = false;
  plain.max_iterations = 1000;
  double t1 = kNaN, t2 = kNaN;
  const Contact2D a = contact_common_normal(i, j, plain, &t1);
  const Contact2D b = contact_common_normal(i, j, GeometryOptions{}, &t2);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_NEAR(a.overlap, b.overlap, 1e-9);
  EXPECT_NEAR(norm(a.normal - b.normal), 0.0, 1e-9);
  EXPECT_GT(a.iterations, b.iterations);
}

}  // namespace
}  // namespace mushy::dem
