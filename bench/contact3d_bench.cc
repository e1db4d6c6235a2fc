// Cost of one 3D contact evaluation: spheroid-spheroid by the alternating common normal
// [4.9–4.15] and by Perram-Wertheim (each cold, warm-started from the previous step, and warm-
// started at rest, i.e. from this configuration's own solution), the pair routine the engine
// calls (pre-test + method + fallback), and grain-wall contacts, against sphere-sphere and
// sphere-plane in the same code and run. Fixed-seed sets of touching configurations like a
// packed bed's (α = 1.67 as in the thesis's chapter 4, random orientations, small overlaps);
// every benchmark sweeps its whole set once per iteration, so per_eval is the cost of one
// evaluation; the summary divides each by its group's sphere baseline.
//
// near/: the pre-tests on pairs as the engine lists them past the bounding spheres (centre
// distance uniform in [2b, 2a], random orientations; 1251 of 4096 touch): each pre-test alone,
// and the pair routine (Perram–Wertheim, cold) with the centre-line test only and with the
// capsule test added (SpheroidPretest).
//
//   build-shapes3d-bench/bin/contact3d_bench                  (5 interleaved repetitions)
//   build-shapes3d-bench/bin/contact3d_bench --benchmark_filter=pair
//
// Measured 2026-12-14, build-h3 (Release), shared 2-core machine under load (ratios are side
// by side in one run, medians of 3): build-h3/bin/contact3d_bench --benchmark_repetitions=3
//   pair/sphere_sphere                   8.4 ns   1
//   pair/spheroid_perram_wertheim_warm   127 ns   15.1×   (cold 228 ns 27×, rest 79 ns 9.4×)
//   pair/spheroid_common_normal_warm     776 ns   92.6×
//   pair/routine_perram_wertheim_warm    151 ns   18.1×   what the engine calls for a touching
//                                                         pair (the goal is ≤ 20×); 195 ns
//                                                         (23×) before touching pairs skipped
//                                                         the capsule test
//   near/pretest_centre_line              15 ns   1.8×    proves 2572 of the 2845 apart
//   near/pretest_capsule                  27 ns   3.3×    proves 2765; either test 2782
//   near/routine_centre_line             112 ns
//   near/routine_capsule                 116 ns   1.03× of centre-line-only (0.975–1.06 over
//                                                 three runs: a wash; the centre-line plane
//                                                 already proves 90 % of the separated pairs)
//   wall/spheroid_frustum                274 ns   79× sphere-plane (sphere-frustum 3.1×)
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/shapes/3d/capsule_bound.h"
#include "dem_service/shapes/3d/frustum.h"
#include "dem_service/shapes/3d/sphere_contact.h"
#include "dem_service/shapes/3d/spheroid_contact.h"
#include "dem_service/shapes/3d/spheroid_plane.h"
#include "support/random.h"

namespace mushy::dem {
namespace {

constexpr std::size_t kPairs = 4096;
constexpr double kR = 1.6e-4;    // m, minor semi-axis b
constexpr double kAlpha = 1.67;  // the thesis's chapter-4 aspect ratio
constexpr double kBox = 0.01;    // m
// Overlaps log-uniform in [1e-5, 1e-2] b, as in contact_bench (a packed bed and a stroke).
constexpr double kOverlapLo = 1e-5, kOverlapHi = 1e-2;
constexpr double kWarmShift = 1e-5;  // previous step: partner moved by this (fraction of b, rad)
constexpr std::uint64_t kSeed = 20241214;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

double log_uniform(Random& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, rng.uniform());
}

Quaternion random_rotation(Random& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1), tau = 2.0 * std::numbers::pi;
  return {s1 * std::sin(tau * u2), s1 * std::cos(tau * u2), s2 * std::sin(tau * u3),
          s2 * std::cos(tau * u3)};
}

Vec3 random_unit(Random& rng) {
  const double z = rng.uniform(-1.0, 1.0), t = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(t), s * std::sin(t), z};
}

Vec3 random_point(Random& rng) {
  return {rng.uniform(0.0, kBox), rng.uniform(0.0, kBox), rng.uniform(0.0, kBox)};
}

struct PairSet {
  std::vector<Spheroid> i, j;
  std::vector<double> warm_s, warm_lambda;  // from the previous-step configuration
  std::vector<double> rest_s, rest_lambda;  // from this configuration
  std::size_t rejected = 0;
};

// j placed so that its point with outward normal −n lies δ behind i's point with normal n:
// that is the common normal and δ its overlap exactly; draws where either method disagrees or
// fails (none expected) are redrawn so that every benchmark sees the same well-posed set.
const PairSet& spheroid_pairs() {
  static const PairSet set = [] {
    PairSet s;
    Random rng(kSeed);
    const GeometryOptions opt;
    while (s.i.size() < kPairs) {
      const Spheroid si{random_point(rng), random_rotation(rng), kAlpha * kR, kR};
      Spheroid sj{{0, 0, 0}, random_rotation(rng), kAlpha * kR, kR};
      const Vec3 n = random_unit(rng);
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      sj.centre = support_point(si, n) - delta * n - support_point(sj, -n);
      double s0 = kNaN, l0 = kNaN;
      const Contact3D cn = contact_common_normal(si, sj, opt, &s0);
      const Contact3D pw = contact_perram_wertheim(si, sj, opt, &l0);
      if (!cn.converged || !pw.converged || std::abs(cn.overlap - delta) > 1e-6 * delta) {
        ++s.rejected;
        continue;
      }
      Spheroid prev = sj;
      prev.centre += kWarmShift * kR * random_unit(rng);
      prev.orientation =
          normalized(Quaternion::from_axis_angle(random_unit(rng), kWarmShift) * prev.orientation);
      double sp = kNaN, lp = kNaN;
      contact_common_normal(si, prev, opt, &sp);
      contact_perram_wertheim(si, prev, opt, &lp);
      s.i.push_back(si);
      s.j.push_back(sj);
      s.warm_s.push_back(sp);
      s.warm_lambda.push_back(lp);
      s.rest_s.push_back(s0);
      s.rest_lambda.push_back(l0);
    }
    return s;
  }();
  return set;
}

const std::vector<Sphere>& sphere_pairs() {
  static const std::vector<Sphere> set = [] {
    std::vector<Sphere> d;
    Random rng(kSeed + 1);
    for (std::size_t k = 0; k < kPairs; ++k) {
      const Sphere a{random_point(rng), kR};
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      d.push_back(a);
      d.push_back({a.centre + (2.0 * kR - delta) * random_unit(rng), kR});
    }
    return d;
  }();
  return set;
}

// Grains pressed into the plane z = 0 and into a cylindrical cavity wall of radius 5 mm.
struct WallSet {
  std::vector<Spheroid> plane_e, wall_e;
  std::vector<Sphere> plane_s, wall_s;
};
constexpr double kCavity = 0.005;

const WallSet& wall_set() {
  static const WallSet set = [] {
    WallSet s;
    Random rng(kSeed + 2);
    for (std::size_t k = 0; k < kPairs; ++k) {
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      Spheroid e{{rng.uniform(0.0, kBox), rng.uniform(0.0, kBox), 0.0},
                 random_rotation(rng),
                 kAlpha * kR,
                 kR};
      e.centre.z = support(e, {0, 0, -1}) - delta;
      s.plane_e.push_back(e);
      s.plane_s.push_back({{e.centre.x, e.centre.y, kR - delta}, kR});
      const double psi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const Vec3 radial{std::cos(psi), std::sin(psi), 0.0};
      Spheroid w{{0, 0, rng.uniform(0.0, kBox)}, random_rotation(rng), kAlpha * kR, kR};
      w.centre += (kCavity - support(w, radial) + delta) * radial;
      s.wall_e.push_back(w);
      s.wall_s.push_back({(kCavity - kR + delta) * radial + Vec3{0, 0, w.centre.z}, kR});
    }
    return s;
  }();
  return set;
}
const FrustumSegment& cavity_wall() {
  static const FrustumSegment f = make_frustum({kCavity, -1.0}, {kCavity, 1.0}, {-1.0, 0.0});
  return f;
}

void set_per_eval(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["per_eval"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

template <class Fn>
void set_quality(benchmark::State& state, Fn&& one) {
  double iterations = 0.0, failures = 0.0;
  for (std::size_t k = 0; k < kPairs; ++k) {
    const Contact3D c = one(k);
    iterations += c.iterations;
    failures += c.converged ? 0.0 : 1.0;
  }
  state.counters["iters"] = iterations / kPairs;
  state.counters["failed"] = failures;
}

enum class Start { kCold, kWarm, kRest };
double start(Start how, const std::vector<double>& warm, const std::vector<double>& rest,
             std::size_t k) {
  return how == Start::kCold ? kNaN : how == Start::kWarm ? warm[k] : rest[k];
}

void sphere_sphere(benchmark::State& state) {
  const std::vector<Sphere>& d = sphere_pairs();
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      Contact3D c = contact_sphere_sphere(d[2 * k], d[2 * k + 1]);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void spheroid_common_normal(benchmark::State& state, Start how) {
  const PairSet& s = spheroid_pairs();
  const GeometryOptions opt;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = start(how, s.warm_s, s.rest_s, k);
      Contact3D c = contact_common_normal(s.i[k], s.j[k], opt, &w);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(w);
    }
  set_per_eval(state, kPairs);
  set_quality(state, [&](std::size_t k) {
    double w = start(how, s.warm_s, s.rest_s, k);
    return contact_common_normal(s.i[k], s.j[k], opt, &w);
  });
}

void spheroid_perram_wertheim(benchmark::State& state, Start how) {
  const PairSet& s = spheroid_pairs();
  const GeometryOptions opt;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = start(how, s.warm_lambda, s.rest_lambda, k);
      Contact3D c = contact_perram_wertheim(s.i[k], s.j[k], opt, &w);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(w);
    }
  set_per_eval(state, kPairs);
  set_quality(state, [&](std::size_t k) {
    double w = start(how, s.warm_lambda, s.rest_lambda, k);
    return contact_perram_wertheim(s.i[k], s.j[k], opt, &w);
  });
}

// contact_spheroid_pair: pre-test, chosen method, fallback; warm-started from the previous step.
void spheroid_pair_routine(benchmark::State& state, SpheroidPairMethod method) {
  const PairSet& s = spheroid_pairs();
  const GeometryOptions opt;
  SpheroidPairCounters count;
  const std::vector<double>& warm =
      method == SpheroidPairMethod::kCommonNormal ? s.warm_s : s.warm_lambda;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = warm[k];
      Contact3D c = contact_spheroid_pair(s.i[k], s.j[k], method, opt, &w, count);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(w);
    }
  set_per_eval(state, kPairs);
  state.counters["failures_per_sweep"] =
      static_cast<double>(count.failures) / static_cast<double>(state.iterations());
}

void sphere_plane(benchmark::State& state) {
  const WallSet& s = wall_set();
  for (auto _ : state)
    for (const Sphere& g : s.plane_s) {
      Contact3D c = contact_sphere_plane(g, {0, 0, 0}, {0, 0, 1});
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void spheroid_plane(benchmark::State& state) {
  const WallSet& s = wall_set();
  for (auto _ : state)
    for (const Spheroid& g : s.plane_e) {
      Contact3D c = contact_spheroid_plane(g, {0, 0, 0}, {0, 0, 1});
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void sphere_frustum(benchmark::State& state) {
  const WallSet& s = wall_set();
  for (auto _ : state)
    for (const Sphere& g : s.wall_s) {
      Contact3D c = contact_frustum(g, cavity_wall());
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void spheroid_frustum(benchmark::State& state) {
  const WallSet& s = wall_set();
  const GeometryOptions opt;
  for (auto _ : state)
    for (const Spheroid& g : s.wall_e) {
      Contact3D c = contact_frustum(g, cavity_wall(), opt);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
  set_quality(state,
              [&](std::size_t k) { return contact_frustum(s.wall_e[k], cavity_wall(), opt); });
}

// Listed pairs as the engine sees them past the bounding spheres: random orientations, centre
// distance uniform in [2b, 2a] (most do not touch), which is where the pre-tests earn their keep.
struct NearSet {
  std::vector<Spheroid> i, j;
  std::size_t touching = 0, centre_line = 0, capsule = 0, either = 0;
};
const NearSet& near_pairs() {
  static const NearSet set = [] {
    NearSet s;
    Random rng(kSeed + 3);
    const GeometryOptions opt;
    for (std::size_t k = 0; k < kPairs; ++k) {
      const Spheroid si{random_point(rng), random_rotation(rng), kAlpha * kR, kR};
      const Spheroid sj{si.centre + rng.uniform(2.0 * kR, 2.0 * kAlpha * kR) * random_unit(rng),
                        random_rotation(rng), kAlpha * kR, kR};
      s.i.push_back(si);
      s.j.push_back(sj);
      double l = kNaN;
      s.touching += contact_perram_wertheim(si, sj, opt, &l).touching;
      const Vec3 r = sj.centre - si.centre, u = normalized(r);
      const bool cl = norm(r) - support(si, u) - support(sj, u) > 0.0;
      const bool cap = prove_apart(si, sj).apart;
      s.centre_line += cl;
      s.capsule += cap;
      s.either += cl || cap;
    }
    return s;
  }();
  return set;
}

// The pre-test alone: prove_apart (capsule distance, then the plane along its direction).
void pretest_capsule(benchmark::State& state) {
  const NearSet& s = near_pairs();
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      SeparationProof p = prove_apart(s.i[k], s.j[k]);
      benchmark::DoNotOptimize(p);
    }
  set_per_eval(state, kPairs);
}
// The original pre-test alone: the separating plane along the centre line.
void pretest_centre_line(benchmark::State& state) {
  const NearSet& s = near_pairs();
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      const Vec3 r = s.j[k].centre - s.i[k].centre;
      const double d = norm(r);
      const Vec3 u = r / d;
      double gap = d - support(s.i[k], u) - support(s.j[k], u);
      benchmark::DoNotOptimize(gap);
    }
  set_per_eval(state, kPairs);
}
// The pair routine on the near set (Perram–Wertheim, cold), with either pre-test.
void near_routine(benchmark::State& state, SpheroidPretest pretest) {
  const NearSet& s = near_pairs();
  const GeometryOptions opt;
  SpheroidPairCounters count;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = kNaN;
      Contact3D c = contact_spheroid_pair(s.i[k], s.j[k], SpheroidPairMethod::kPerramWertheim, opt,
                                          &w, count, pretest);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
  state.counters["separated"] =
      static_cast<double>(count.separated) / static_cast<double>(state.iterations() * kPairs);
}

void register_all() {
  benchmark::RegisterBenchmark("pair/sphere_sphere", sphere_sphere);
  for (const auto& [how, tag] : {std::pair{Start::kCold, "cold"}, std::pair{Start::kWarm, "warm"},
                                 std::pair{Start::kRest, "rest"}}) {
    benchmark::RegisterBenchmark((std::string("pair/spheroid_common_normal_") + tag).c_str(),
                                 spheroid_common_normal, how);
    benchmark::RegisterBenchmark((std::string("pair/spheroid_perram_wertheim_") + tag).c_str(),
                                 spheroid_perram_wertheim, how);
  }
  benchmark::RegisterBenchmark("pair/routine_common_normal_warm", spheroid_pair_routine,
                               SpheroidPairMethod::kCommonNormal);
  benchmark::RegisterBenchmark("pair/routine_perram_wertheim_warm", spheroid_pair_routine,
                               SpheroidPairMethod::kPerramWertheim);
  benchmark::RegisterBenchmark("near/sphere_sphere", sphere_sphere);
  benchmark::RegisterBenchmark("near/pretest_centre_line", pretest_centre_line);
  benchmark::RegisterBenchmark("near/pretest_capsule", pretest_capsule);
  benchmark::RegisterBenchmark("near/routine_centre_line", near_routine,
                               SpheroidPretest::kCentreLine);
  benchmark::RegisterBenchmark("near/routine_capsule", near_routine, SpheroidPretest::kCapsule);
  benchmark::RegisterBenchmark("wall/sphere_plane", sphere_plane);
  benchmark::RegisterBenchmark("wall/spheroid_plane", spheroid_plane);
  benchmark::RegisterBenchmark("wall/sphere_frustum", sphere_frustum);
  benchmark::RegisterBenchmark("wall/spheroid_frustum", spheroid_frustum);
}

std::string baseline(const std::string& name) {
  if (name.rfind("pair/", 0) == 0) return "pair/sphere_sphere";
  if (name.rfind("wall/", 0) == 0) return "wall/sphere_plane";
  if (name == "near/routine_capsule") return "near/routine_centre_line";
  if (name.rfind("near/", 0) == 0) return "pair/sphere_sphere";
  return "";
}

}  // namespace
}  // namespace mushy::dem

int main(int argc, char** argv) {
  std::vector<std::string> defaults{"--benchmark_repetitions=5",
                                    "--benchmark_enable_random_interleaving=true",
                                    "--benchmark_min_time=0.2"};
  std::vector<char*> args = mushy::bench::with_default_flags(argc, argv, defaults);
  int n = static_cast<int>(args.size()) - 1;
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

  const auto& s = mushy::dem::spheroid_pairs();
  std::printf(
      "contact sets: %zu pairs each, alpha = %g, b = %g m, overlaps log-uniform in [%g, %g] b "
      "(%zu spheroid draws rejected); warm = from the partner moved by %g b and turned by %g "
      "rad, rest = unmoved\n",
      mushy::dem::kPairs, mushy::dem::kAlpha, mushy::dem::kR, mushy::dem::kOverlapLo,
      mushy::dem::kOverlapHi, s.rejected, mushy::dem::kWarmShift, mushy::dem::kWarmShift);
  const auto& ns = mushy::dem::near_pairs();
  std::printf(
      "near set: %zu pairs at centre distance in [2b, 2a]: %zu touching; proved apart by the "
      "centre line %zu, by the capsule test %zu, by either %zu\n",
      mushy::dem::kPairs, ns.touching, ns.centre_line, ns.capsule, ns.either);
  mushy::dem::register_all();
  mushy::bench::RatioReporter reporter("per_eval", mushy::dem::baseline, 1e9, "ns/eval",
                                       benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
