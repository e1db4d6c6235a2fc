// Randomised sweep (fixed seed) over shapes, orientations and separations. Counts how often the
// thesis's common-normal iteration fails, and checks that Perram–Wertheim never does.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <string>

#include "dem_service/shapes/2d/ellipse_contact.h"
#include "tests/geometry/geometry_reference.h"

namespace mushy::dem {
namespace {

using testing::kPi;
using testing::unit;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Tally {
  int pairs = 0;
  int cn_not_converged = 0;     // converged = false
  int plain_not_converged = 0;  // the same with the thesis's plain alternation (no secant)
  int plain_wrong_root = 0;
  int cn_wrong_root = 0;  // converged, but not the minimum-overlap common normal
  int pw_not_converged = 0;
  int pw_below_minimum = 0;        // δ_PW < δ_min: impossible if PW's normal is any normal
  double max_pw_excess_rel = 0.0;  // max (δ_PW − δ_min) / δ_min² · b_min, small overlaps only
};

struct Pair {
  Ellipse i, j;
  double b_min;
};

Pair random_pair(std::mt19937& rng) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), alpha(1.0, 3.0), size(0.7, 1.4);
  const double bi = 1.0, bj = size(rng);
  Pair p{{{0.0, 0.0}, ang(rng), bi * alpha(rng), bi},
         {{0.0, 0.0}, ang(rng), bj * alpha(rng), bj},
         std::min(bi, bj)};
  return p;
}

void tally_pair(const Pair& p, double ref_overlap, Tally* t) {
  const GeometryOptions opt;
  double theta = kNaN, lambda = kNaN;
  const Contact2D cn = contact_common_normal(p.i, p.j, opt, &theta);
  const Contact2D pw = contact_perram_wertheim(p.i, p.j, opt, &lambda);
  ++t->pairs;
  if (!cn.converged) {
    ++t->cn_not_converged;
  } else if (std::abs(cn.overlap - ref_overlap) > 1e-7) {
    ++t->cn_wrong_root;
  }
  GeometryOptions plain;
  plain.secant_acceleration = false;
  double theta_plain = kNaN;
  const Contact2D cp = contact_common_normal(p.i, p.j, plain, &theta_plain);
  if (!cp.converged) {
    ++t->plain_not_converged;
  } else if (std::abs(cp.overlap - ref_overlap) > 1e-7) {
    ++t->plain_wrong_root;
  }
  if (!pw.converged) ++t->pw_not_converged;
  if (pw.overlap < ref_overlap - 1e-9) ++t->pw_below_minimum;
  if (std::abs(ref_overlap) > 1e-6 && std::abs(ref_overlap) < 0.1 * p.b_min) {
    t->max_pw_excess_rel = std::max(
        t->max_pw_excess_rel, (pw.overlap - ref_overlap) / (ref_overlap * ref_overlap) * p.b_min);
  }
}

void report(const std::string& name, const Tally& t) {
  std::cout << name << ": pairs " << t.pairs << ", common normal not converged "
            << t.cn_not_converged << ", converged to a wrong root " << t.cn_wrong_root
            << " (plain alternation: " << t.plain_not_converged << ", " << t.plain_wrong_root << ")"
            << "; PW not converged " << t.pw_not_converged << ", PW max (δ_PW−δ)/δ²·b "
            << t.max_pw_excess_rel << "\n";
  ::testing::Test::RecordProperty(name + "_pairs", t.pairs);
  ::testing::Test::RecordProperty(name + "_cn_not_converged", t.cn_not_converged);
  ::testing::Test::RecordProperty(name + "_cn_wrong_root", t.cn_wrong_root);
  ::testing::Test::RecordProperty(name + "_plain_not_converged", t.plain_not_converged);
  ::testing::Test::RecordProperty(name + "_plain_wrong_root", t.plain_wrong_root);
  ::testing::Test::RecordProperty(name + "_pw_not_converged", t.pw_not_converged);
}

// DEM-like overlaps: δ/b_min uniform in [−0.02, 0.05], placed by bisection on d along u.
TEST(GeometrySweep, SmallOverlaps) {
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), target(-0.02, 0.05);
  Tally t;
  for (int k = 0; k < 2000; ++k) {
    Pair p = random_pair(rng);
    const Vec2 u = unit(ang(rng));
    const double want = target(rng) * p.b_min;
    double lo = 0.0, hi = p.i.a + p.j.a + 0.1;  // overlap(lo) > want > overlap(hi)
    // Placement only (the reference below is independent): bisection on the PW overlap.
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      p.j.centre = mid * u;
      double lambda = kNaN;
      (contact_perram_wertheim(p.i, p.j, GeometryOptions{}, &lambda).overlap > want ? lo : hi) =
          mid;
    }
    p.j.centre = 0.5 * (lo + hi) * u;
    tally_pair(p, testing::reference_contact(p.i, p.j, 1000).overlap, &t);
  }
  report("small_overlaps", t);
  EXPECT_EQ(t.pw_not_converged, 0);
  EXPECT_EQ(t.pw_below_minimum, 0);
  EXPECT_LT(t.max_pw_excess_rel, 2.0);  // the O(δ²) agreement, as a bound on the constant
  // At DEM overlaps the accelerated common normal should essentially never fail.
  EXPECT_LE(t.cn_not_converged + t.cn_wrong_root, t.pairs / 1000);
}

// Every separation from deep overlap to apart: d uniform in [0.2 (b_i + b_j), a_i + a_j],
// tallied by the reference overlap δ/b_min.
TEST(GeometrySweep, AllSeparations) {
  std::mt19937 rng(977);
  std::uniform_real_distribution<double> ang(0.0, 2.0 * kPi), unit01(0.0, 1.0);
  const std::array<double, 4> edges = {0.0, 0.1, 0.5, 1e300};  // bins: gap, <0.1, <0.5, deep
  std::array<Tally, 5> bins;
  Tally all;
  for (int k = 0; k < 2500; ++k) {
    Pair p = random_pair(rng);
    const double dmin = 0.2 * (p.i.b + p.j.b), dmax = p.i.a + p.j.a;
    p.j.centre = (dmin + (dmax - dmin) * unit01(rng)) * unit(ang(rng));
    const double ref = testing::reference_contact(p.i, p.j, 1000).overlap;
    std::size_t bin = 0;
    while (bin < edges.size() && ref / p.b_min >= edges[bin]) ++bin;
    tally_pair(p, ref, &bins[bin]);
    tally_pair(p, ref, &all);
  }
  const char* names[] = {"gap", "overlap_0_to_0.1b", "overlap_0.1b_to_0.5b", "overlap_over_0.5b",
                         "unused"};
  for (std::size_t b = 0; b < 4; ++b) report(std::string("all_separations_") + names[b], bins[b]);
  report("all_separations", all);
  EXPECT_EQ(all.pw_not_converged, 0);
  EXPECT_EQ(all.pw_below_minimum, 0);
}

}  // namespace
}  // namespace mushy::dem
