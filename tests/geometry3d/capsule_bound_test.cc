// The exact pre-tests of capsule_bound.h and frustum_depth_bound: the capsule contains the
// spheroid (dense surface sampling), the segment distance against a ternary search, no
// touching pair ever proved apart (10⁵ random pairs with known overlap, touching and
// near-touching, and 10⁵ random placements against Perram–Wertheim), the proved gap a lower
// bound of the true distance, and the wall bound above the sampled penetration.
#include "dem_service/shapes/3d/capsule_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dem_service/shapes/3d/frustum.h"
#include "dem_service/shapes/3d/spheroid_contact.h"
#include "geometry3d_reference.h"

namespace mushy::dem {
namespace {

using testing::random_rotation;
using testing::random_unit;
using testing::sample_surface;

double distance_to_segment(Vec3 x, const CapsuleBound& c) {
  const double s = std::clamp(dot(x - c.centre, c.axis), -c.half_length, c.half_length);
  return norm(x - (c.centre + s * c.axis));
}

TEST(CapsuleBound, ContainsTheSpheroidAndTouchesItAtTheTipsAndEquator) {
  Random rng(3);
  for (const double alpha : {1.0, 1.2, 1.67, 3.0, 0.6}) {
    const Spheroid s{{0.1, -0.2, 0.3}, random_rotation(rng), alpha, 1.0};
    const CapsuleBound c = bounding_capsule(s);
    double worst = -1.0;
    for (const Vec3& x : sample_surface(s, 60, 40))
      worst = std::max(worst, distance_to_segment(x, c) - c.radius);
    EXPECT_LE(worst, 1e-12) << "alpha " << alpha;
    EXPECT_GE(worst, -1e-12) << "alpha " << alpha;  // the tips and the equator lie on it
  }
}

TEST(CapsuleBound, SegmentDistanceMatchesATernarySearch) {
  Random rng(5);
  for (int k = 0; k < 400; ++k) {
    CapsuleBound i{{0, 0, 0}, random_unit(rng), rng.uniform(0.0, 1.0), 1.0};
    CapsuleBound j{random_unit(rng) * rng.uniform(0.0, 3.0), random_unit(rng),
                   rng.uniform(0.0, 1.0), 1.0};
    if (k % 4 == 0) j.axis = i.axis;       // parallel
    if (k % 4 == 1) j.axis = -i.axis;      // antiparallel
    if (k % 10 == 2) i.half_length = 0.0;  // a sphere
    const double d = norm(segment_gap(i, j));
    // Independent: the distance from P(s) to segment j (clamped projection) is convex in s, so a
    // ternary search over s finds the minimum.
    auto g = [&](double s) { return distance_to_segment(i.centre + s * i.axis, j); };
    double lo = -i.half_length, hi = i.half_length;
    for (int it = 0; it < 200; ++it) {
      const double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;
      if (g(m1) < g(m2))
        hi = m2;
      else
        lo = m1;
    }
    EXPECT_NEAR(d, g(0.5 * (lo + hi)), 1e-12) << k;
  }
}

// j placed so that its point with outward normal −n lies δ behind i's point with normal n: the
// line is the common normal and δ the overlap (δ < 0: the spheroids are exactly −δ apart, the
// slab between the two tangent planes).
struct KnownPair {
  Spheroid i, j;
  double delta;
};
KnownPair known_pair(Random& rng, double delta) {
  const double ai = rng.uniform(1.0, 2.5), aj = rng.uniform(1.0, 2.5);
  const Spheroid i{
      {rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)}, random_rotation(rng), ai, 1.0};
  Spheroid j{{0, 0, 0}, random_rotation(rng), aj, 1.0};
  const Vec3 n = random_unit(rng);
  j.centre = support_point(i, n) - delta * n - support_point(j, -n);
  return {i, j, delta};
}

TEST(CapsulePretest, NeverRejectsATouchingPairAndItsGapIsALowerBound) {
  Random rng(7);
  int rejected_far = 0, far = 0;
  for (int k = 0; k < 100000; ++k) {
    // |δ| log-uniform in [1e-12, 0.3] b, either sign: deep, shallow and near-tangent contacts.
    const double mag = 1e-12 * std::pow(3e11, rng.uniform());
    const double delta = (k % 2 == 0 ? 1.0 : -1.0) * mag;
    const KnownPair p = known_pair(rng, delta);
    const SeparationProof proof = prove_apart(p.i, p.j);
    if (delta > 0.0) {
      ASSERT_FALSE(proof.apart) << "touching pair " << k << " (overlap " << delta
                                << ") proved apart, gap " << proof.gap;
    } else if (proof.apart) {
      ASSERT_LE(proof.gap, -delta * (1.0 + 1e-9) + 1e-14) << k;
    }
    if (delta < -0.05) {
      ++far;
      rejected_far += proof.apart ? 1 : 0;
    }
  }
  // Not a property of exactness but of usefulness: pairs 5 % of b apart or more are mostly
  // caught (the centre-line plane catches far fewer of them).
  EXPECT_GT(rejected_far, 0.8 * far) << rejected_far << " of " << far;
}

TEST(CapsulePretest, AgreesWithPerramWertheimOnRandomPlacements) {
  Random rng(11);
  const GeometryOptions opt;
  int touching = 0, apart = 0, false_rejections = 0;
  for (int k = 0; k < 100000; ++k) {
    const double ai = rng.uniform(1.0, 2.5), aj = rng.uniform(1.0, 2.5);
    const Spheroid i{{0, 0, 0}, random_rotation(rng), ai, 1.0};
    const Spheroid j{random_unit(rng) * rng.uniform(0.0, ai + aj), random_rotation(rng), aj, 1.0};
    double lambda = std::nan("");
    const Contact3D c = contact_perram_wertheim(i, j, opt, &lambda);
    ASSERT_TRUE(c.converged);
    const bool proved = prove_apart(i, j).apart;
    // F(λ*) < 1 iff they overlap; a pair proved apart must have F(λ*) ≥ 1 (to rounding).
    if (proved && perram_wertheim_function(i, j, lambda) < 1.0 - 1e-12) ++false_rejections;
    touching += c.touching ? 1 : 0;
    apart += proved ? 1 : 0;
  }
  EXPECT_EQ(false_rejections, 0);
  EXPECT_GT(touching, 10000);
  EXPECT_GT(apart, 10000);
}

TEST(CapsulePretest, PairRoutineGivesTheSameVerdictWithEitherPretest) {
  Random rng(13);
  const GeometryOptions opt;
  SpheroidPairCounters with, without;
  for (int k = 0; k < 20000; ++k) {
    const double delta = rng.uniform(-0.3, 0.3);
    const KnownPair p = known_pair(rng, delta);
    for (const auto method :
         {SpheroidPairMethod::kPerramWertheim, SpheroidPairMethod::kCommonNormal}) {
      double w1 = std::nan(""), w2 = std::nan("");
      const Contact3D a =
          contact_spheroid_pair(p.i, p.j, method, opt, &w1, with, SpheroidPretest::kCapsule);
      const Contact3D b =
          contact_spheroid_pair(p.i, p.j, method, opt, &w2, without, SpheroidPretest::kCentreLine);
      ASSERT_EQ(a.touching, b.touching) << k << " delta " << delta;
      ASSERT_EQ(a.touching, delta > 0.0) << k << " delta " << delta;
      if (a.touching) {
        EXPECT_EQ(a.overlap, b.overlap);  // same method, same start
      }
    }
  }
  EXPECT_GT(with.separated, without.separated);
}

// Penetration of x beyond the frustum's generator line in its meridian plane.
double depth(const FrustumSegment& f, Vec3 x) {
  const Vec2 m{std::hypot(x.x, x.y), x.z};
  return -dot(m - f.p0, f.inward);
}

TEST(FrustumDepthBound, BoundsTheSampledPenetrationOfCavityWallsAndCores) {
  Random rng(17);
  const FrustumSegment walls[] = {make_frustum({5.0, -10.0}, {5.0, 10.0}, {-1.0, 0.0}),
                                  make_frustum({3.0, -10.0}, {8.0, 10.0}, {-4.0, 1.0}),
                                  make_frustum({2.0, -10.0}, {2.0, 10.0}, {1.0, 0.0})};
  const GeometryOptions opt;
  int skipped = 0;
  for (const FrustumSegment& f : walls)
    for (int k = 0; k < 300; ++k) {
      const double psi = rng.uniform(0.0, 2.0 * testing::kPi);
      const double rho = rng.uniform(0.5, 7.0);
      const Spheroid s{{rho * std::cos(psi), rho * std::sin(psi), rng.uniform(-3.0, 3.0)},
                       random_rotation(rng),
                       rng.uniform(1.0, 2.0),
                       0.6};
      double sampled = -1e300;
      for (const Vec3& x : sample_surface(s, 40, 40)) sampled = std::max(sampled, depth(f, x));
      const double bound = frustum_depth_bound(s, f);
      EXPECT_GE(bound, sampled - 1e-12);
      if (bound <= 0.0) {
        ++skipped;
        EXPECT_FALSE(contact_frustum(s, f, opt).touching);
      }
    }
  EXPECT_GT(skipped, 100);
}

}  // namespace
}  // namespace mushy::dem
