// Spheroid-spheroid contact, both methods: closed forms (coaxial, side by side, crossed), the
// sphere limit, rigid-motion invariance, a brute-force common normal, agreement of the methods
// on random configurations, [4.15], the Perram–Wertheim scaling factor, warm starts, and the
// pair routine's pre-test and failure counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dem_service/shapes/3d/sphere_contact.h"
#include "dem_service/shapes/3d/spheroid_contact.h"
#include "tests/geometry3d/geometry3d_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::random_rotation;
using testing::random_unit;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kAlpha = 1.67;

enum class Method { kCommonNormal, kPerramWertheim };

Contact3D run(Method m, const Spheroid& i, const Spheroid& j, double* warm = nullptr) {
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

void expect_contact(const Contact3D& c, double overlap, Vec3 normal, Vec3 point,
                    double tol = 1e-10) {
  EXPECT_TRUE(c.converged);
  EXPECT_NEAR(c.overlap, overlap, tol);
  EXPECT_NEAR(norm(c.normal - normal), 0.0, tol);
  EXPECT_NEAR(norm(c.point - point), 0.0, tol);
  EXPECT_EQ(c.touching, overlap > 0.0);
}

// A spheroid whose axis points along dir.
Spheroid along(Vec3 centre, Vec3 dir, double a, double b) {
  return {centre, Quaternion::from_to({0, 0, 1}, dir), a, b};
}

TEST_P(PairContact, CoaxialTipToTip) {
  // δ = a_i + a_j − d (both prolate, different sizes; δ below the tips' curvature radii).
  const Spheroid i = along({0, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  const Spheroid j = along({3.0, 0, 0}, {-1, 0, 0}, 1.5, 1.2);
  expect_contact(run(GetParam(), i, j), kAlpha + 1.5 - 3.0, {1, 0, 0},
                 {0.5 * (kAlpha + 3.0 - 1.5), 0, 0});
  // Oblate: a is the short axis.
  const Spheroid oi = along({0, 0, 0}, {0, 1, 0}, 0.5, 1.0),
                 oj = along({0, 0.95, 0}, {0, 1, 0}, 0.5, 1.0);
  expect_contact(run(GetParam(), oi, oj), 0.05, {0, 1, 0}, {0, 0.475, 0});
}

TEST_P(PairContact, SideBySide) {
  // Parallel axes, centres across them: δ = b_i + b_j − d.
  const Vec3 ax = normalized(Vec3{1, 1, 1}), across = any_perpendicular(ax);
  const Spheroid i = along({0, 0, 0}, ax, kAlpha, 1.0);
  const Spheroid j = along(1.85 * across, ax, kAlpha * 0.9, 0.9);
  expect_contact(run(GetParam(), i, j), 1.0 + 0.9 - 1.85, across, 0.975 * across);
}

TEST_P(PairContact, CrossedAtRightAngles) {
  // Axes x and y, centres along z: δ = b_i + b_j − d.
  const Spheroid i = along({0, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  const Spheroid j = along({0, 0, 1.96}, {0, 1, 0}, kAlpha, 1.0);
  expect_contact(run(GetParam(), i, j), 0.04, {0, 0, 1}, {0, 0, 0.98});
  // Tip of i against the side of j: δ = a_i + b_j − d.
  const Spheroid k = along({2.6, 0, 0}, {0, 0, 1}, kAlpha, 1.0);
  expect_contact(run(GetParam(), i, k), kAlpha + 1.0 - 2.6, {1, 0, 0},
                 {0.5 * (kAlpha + 1.6), 0, 0});
}

TEST_P(PairContact, SphereLimitReproducesSphereSphere) {
  Random rng(41);
  for (int k = 0; k < 200; ++k) {
    const double ri = rng.uniform(0.5, 1.5), rj = rng.uniform(0.5, 1.5);
    const double eps = 1e-9;  // α − 1
    const Vec3 u = random_unit(rng);
    const double d = (ri + rj) * rng.uniform(0.9, 1.1);
    const Spheroid i{{0.3, -0.2, 0.1}, random_rotation(rng), ri * (1 + eps), ri};
    const Spheroid j{i.centre + d * u, random_rotation(rng), rj * (1 + eps), rj};
    const Contact3D c = run(GetParam(), i, j);
    const Contact3D ref = contact_sphere_sphere({i.centre, ri}, {j.centre, rj});
    EXPECT_TRUE(c.converged);
    EXPECT_NEAR(c.overlap, ref.overlap, 1e-8);
    EXPECT_NEAR(norm(c.normal - ref.normal), 0.0, 1e-8);
    EXPECT_NEAR(norm(c.point - ref.point), 0.0, 1e-8);
    EXPECT_LE(c.iterations, 4);
  }
}

// Random touching pairs: j placed so that its point with outward normal −n lies δ behind i's
// point with normal n: that is the common normal and δ its overlap, exactly.
struct Placed {
  Spheroid i, j;
  Vec3 n;
  double delta;
};
Placed place(Random& rng, double a_i, double a_j, double delta) {
  Placed p;
  p.i = {
      {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, random_rotation(rng), a_i, 1.0};
  p.j = {{0, 0, 0}, random_rotation(rng), a_j, 1.0};
  p.n = random_unit(rng);
  p.delta = delta;
  p.j.centre = support_point(p.i, p.n) - delta * p.n - support_point(p.j, -p.n);
  return p;
}

TEST_P(PairContact, PlacedContactsAndTheBruteForceCommonNormal) {
  Random rng(42);
  for (int k = 0; k < 40; ++k) {
    const Placed p = place(rng, kAlpha, rng.uniform(0.6, 2.5), std::pow(10.0, rng.uniform(-5, -1)));
    const Contact3D c = run(GetParam(), p.i, p.j);
    const testing::ReferenceContact ref = testing::reference_contact(p.i, p.j, 4000);
    ASSERT_TRUE(c.converged) << k;
    EXPECT_NEAR(ref.overlap, p.delta, 1e-9) << k;
    if (GetParam() == Method::kCommonNormal) {
      EXPECT_NEAR(c.overlap, p.delta, 1e-9 + 1e-7 * p.delta) << k;
      EXPECT_NEAR(norm(c.normal - p.n), 0.0, 1e-7) << k;
    } else {
      // Never below the common-normal overlap, above it by O(δ²).
      EXPECT_GE(c.overlap, p.delta - 1e-12) << k;
      EXPECT_LE(c.overlap - p.delta, 0.5 * p.delta * p.delta + 1e-12) << k;
    }
  }
}

TEST_P(PairContact, SeparatedPairsReportTheGap) {
  Random rng(43);
  for (int k = 0; k < 20; ++k) {
    const Placed p = place(rng, kAlpha, kAlpha, -rng.uniform(0.001, 0.3));
    const Contact3D c = run(GetParam(), p.i, p.j);
    EXPECT_TRUE(c.converged);
    EXPECT_FALSE(c.touching);
    if (GetParam() == Method::kCommonNormal)
      EXPECT_NEAR(c.overlap, p.delta, 1e-9) << k;
    else
      EXPECT_GE(c.overlap, p.delta - 1e-12) << k;
    EXPECT_LT(c.overlap, 0.0);
  }
}

TEST_P(PairContact, InvariantUnderRigidMotionAndSwap) {
  Random rng(44);
  for (int k = 0; k < 20; ++k) {
    const Placed p = place(rng, kAlpha, 1.3, 0.01);
    const Contact3D c = run(GetParam(), p.i, p.j);
    const Quaternion g = random_rotation(rng);
    const Vec3 shift = random_unit(rng) * 10.0;
    auto move = [&](const Spheroid& s) {
      return Spheroid{rotate(g, s.centre) + shift, g * s.orientation, s.a, s.b};
    };
    const Contact3D m = run(GetParam(), move(p.i), move(p.j));
    EXPECT_NEAR(m.overlap, c.overlap, 1e-10);
    EXPECT_NEAR(norm(m.normal - rotate(g, c.normal)), 0.0, 1e-8);
    EXPECT_NEAR(norm(m.point - (rotate(g, c.point) + shift)), 0.0, 1e-8);
    const Contact3D s = run(GetParam(), p.j, p.i);
    EXPECT_NEAR(s.overlap, c.overlap, 1e-10);
    EXPECT_NEAR(norm(s.normal + c.normal), 0.0, 1e-8);
  }
}

TEST_P(PairContact, WarmStartFromTheSolutionConvergesAtOnce) {
  Random rng(45);
  for (int k = 0; k < 50; ++k) {
    const Placed p = place(rng, kAlpha, kAlpha, 1e-3);
    double warm = kNaN;
    const Contact3D cold = run(GetParam(), p.i, p.j, &warm);
    ASSERT_TRUE(std::isfinite(warm));
    const Contact3D again = run(GetParam(), p.i, p.j, &warm);
    EXPECT_TRUE(again.converged);
    EXPECT_LE(again.iterations, GetParam() == Method::kCommonNormal ? 1 : 2);
    EXPECT_LE(again.iterations, cold.iterations);
    EXPECT_NEAR(again.overlap, cold.overlap, 1e-12);
  }
}

// The two methods on many random configurations with overlaps like a packed bed's
// (log-uniform 1e-6 .. 1e-2 b) and some deeper ones (to 0.1 b).
TEST(PairMethods, AgreeOnRandomConfigurations) {
  Random rng(46);
  double worst_rel = 0.0;
  int n = 0;
  for (int k = 0; k < 2000; ++k) {
    const double delta = std::pow(10.0, rng.uniform(-6, -1));
    const Placed p =
        place(rng, kAlpha, rng.uniform() < 0.5 ? kAlpha : rng.uniform(0.5, 3.0), delta);
    const Contact3D cn = run(Method::kCommonNormal, p.i, p.j);
    const Contact3D pw = run(Method::kPerramWertheim, p.i, p.j);
    ASSERT_TRUE(pw.converged) << k;
    ASSERT_TRUE(cn.converged) << k;
    EXPECT_NEAR(cn.overlap, delta, 1e-10 + 1e-7 * delta) << k;
    EXPECT_GE(pw.overlap, cn.overlap - 1e-12) << k;
    EXPECT_LE(pw.overlap - cn.overlap, 0.5 * delta * delta + 1e-12) << k;
    EXPECT_LT(norm(pw.normal - cn.normal), 2.0 * delta + 1e-8) << k;
    worst_rel = std::max(worst_rel, (pw.overlap - cn.overlap) / (delta * delta));
    ++n;
  }
  RecordProperty("worst_pw_excess_over_delta_squared", std::to_string(worst_rel));
  std::printf("[ info ] %d pairs: Perram-Wertheim overlap - common normal <= %.3g delta^2\n", n,
              worst_rel);
}

TEST(PairMethods, ThesisOverlapFormulaAtConvergence) {
  // [4.15]: δ = |A_iB_i| + |A_jB_j| − |B_iB_j| from the converged common normal.
  Random rng(47);
  for (int k = 0; k < 50; ++k) {
    const Placed p = place(rng, kAlpha, kAlpha, 0.02);
    const Contact3D c = run(Method::kCommonNormal, p.i, p.j);
    const Vec3 a_i = c.point + 0.5 * c.overlap * c.normal,
               a_j = c.point - 0.5 * c.overlap * c.normal;
    const Vec3 b_i = axis_point(p.i, a_i), b_j = axis_point(p.j, a_j);
    EXPECT_NEAR(norm(a_i - b_i) + norm(a_j - b_j) - norm(b_i - b_j), c.overlap, 1e-9) << k;
  }
}

TEST(PairMethods, PerramWertheimScalingFactor) {
  // δ = (1 − μ)(h_i(n) + h_j(−n)), μ = √F(λ*), and F(λ*) < 1 iff overlapping.
  Random rng(48);
  for (int k = 0; k < 100; ++k) {
    const Placed p = place(rng, kAlpha, rng.uniform(0.5, 2.0), rng.uniform(-0.2, 0.2));
    double lambda = kNaN;
    const Contact3D c = run(Method::kPerramWertheim, p.i, p.j, &lambda);
    const double mu = std::sqrt(perram_wertheim_function(p.i, p.j, lambda));
    const double sum = support(p.i, c.normal) + support(p.j, c.normal);
    EXPECT_NEAR(c.overlap, (1.0 - mu) * sum, 1e-10) << k;
    EXPECT_EQ(mu < 1.0, c.touching) << k;
    // λ* maximises F.
    EXPECT_GE(perram_wertheim_function(p.i, p.j, lambda) + 1e-14,
              perram_wertheim_function(p.i, p.j, std::clamp(lambda + 1e-3, 0.0, 1.0)));
    EXPECT_GE(perram_wertheim_function(p.i, p.j, lambda) + 1e-14,
              perram_wertheim_function(p.i, p.j, std::clamp(lambda - 1e-3, 0.0, 1.0)));
  }
}

TEST(PairRoutine, PretestFallbackAndCounts) {
  const GeometryOptions opt;
  SpheroidPairCounters count;
  // Apart along the line of centres: proved by the pre-test.
  const Spheroid i = along({0, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  const Spheroid far = along({4.0, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  double warm = kNaN;
  Contact3D c = contact_spheroid_pair(i, far, SpheroidPairMethod::kCommonNormal, opt, &warm, count);
  EXPECT_FALSE(c.touching);
  EXPECT_NEAR(c.overlap, 2 * kAlpha - 4.0, 1e-14);
  EXPECT_EQ(count.separated, 1u);
  // Coaxial tips overlapping by more than the sum of the tips' radii of curvature.
  const Spheroid deep = along({2 * kAlpha - 1.5, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  c = contact_common_normal(i, deep, opt, &warm);
  EXPECT_FALSE(c.converged);  // δ = 1.5 >= 2 b²/a ≈ 1.198: not the separation's maximum
  EXPECT_TRUE(std::isnan(warm));
  c = contact_spheroid_pair(i, deep, SpheroidPairMethod::kCommonNormal, opt, &warm, count);
  EXPECT_EQ(count.failures, 1u);
  EXPECT_EQ(count.fallback_failures, 0u);
  EXPECT_TRUE(c.converged);  // from the Perram–Wertheim fallback
  EXPECT_TRUE(c.touching);
  EXPECT_EQ(count.evaluations, 2u);
  // Perram–Wertheim directly: no failure.
  c = contact_spheroid_pair(i, deep, SpheroidPairMethod::kPerramWertheim, opt, &warm, count);
  EXPECT_EQ(count.failures, 1u);
  EXPECT_TRUE(std::isfinite(warm));
  // An iteration cap too small to converge is reported, never hidden.
  GeometryOptions tight;
  tight.max_iterations = 1;
  const Placed p = [] {
    Random rng(49);
    return place(rng, kAlpha, kAlpha, 1e-3);
  }();
  double w2 = kNaN;
  EXPECT_FALSE(contact_perram_wertheim(p.i, p.j, tight, &w2).converged);
  w2 = kNaN;
  EXPECT_FALSE(contact_common_normal(p.i, p.j, tight, &w2).converged);
}

TEST(PairRoutine, CoincidentCentres) {
  const Spheroid i = along({0, 0, 0}, {1, 0, 0}, kAlpha, 1.0);
  const Spheroid j = along({0, 0, 0}, {0, 1, 0}, kAlpha, 1.0);
  for (Method m : {Method::kCommonNormal, Method::kPerramWertheim}) {
    const Contact3D c = run(m, i, j);
    EXPECT_NEAR(c.overlap, 2.0, 1e-14);  // the way out is along z, across both: b + b
    EXPECT_NEAR(std::abs(c.normal.z), 1.0, 1e-14);
  }
}

}  // namespace
}  // namespace mushy::dem
