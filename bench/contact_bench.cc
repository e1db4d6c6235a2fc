// Cost of one pair-contact evaluation: ellipse-ellipse by the common-normal method [2.3] and
// by Perram-Wertheim (each cold, warm-started from the previous step, and warm-started at
// rest, i.e. from this configuration's own solution), disc-disc, and grain-segment, all on
// fixed-seed sets of touching configurations like those of a packed bed (α = 2, random
// orientations, small overlaps). Every benchmark sweeps its whole set once per iteration, so
// the per_eval counter is the cost of one evaluation; the summary at the end divides each by
// the disc baseline measured in the same run.
//
//   build-bench/bin/contact_bench                       (5 interleaved repetitions)
//   build-bench/bin/contact_bench --benchmark_filter=pair
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/engine2d/shape_kernels.h"
#include "dem_service/particles/particles.h"
#include "dem_service/shapes/2d/disc_contact.h"
#include "dem_service/shapes/2d/ellipse_contact.h"
#include "dem_service/shapes/2d/ellipse_wall.h"
#include "support/random.h"

namespace mushy::dem {
namespace {

constexpr std::size_t kPairs = 4096;
constexpr double kR = 1.6e-4;   // m, minor semi-axis of the default case's grains
constexpr double kAlpha = 2.0;  // aspect ratio
constexpr double kBox = 0.01;   // m, centres spread over the default 10 mm magnet
// Overlaps are drawn log-uniform in [1e-5, 1e-2] b: the default case's packed bed has a mean
// overlap of ~2e-4 b and a maximum of ~1e-3 b; the stroke stays below 1e-2 b.
constexpr double kOverlapLo = 1e-5, kOverlapHi = 1e-2;
// "Previous step" of a warm start: the partner moved by this much (fraction of b, radians).
// In the default stroke the die moves 1 mm/s x 9.6 us = 1e-8 m = 6e-5 b per step, and
// neighbouring grains move less relative to each other.
constexpr double kWarmShift = 1e-5;
constexpr std::uint64_t kSeed = 20240601;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

struct PairSet {
  std::vector<Ellipse> i, j;
  std::vector<double> warm_theta, warm_lambda;  // from the previous-step configuration
  std::vector<double> rest_theta, rest_lambda;  // from this configuration (a pair at rest)
  Particles particles;                          // the same pairs as grains 2k, 2k+1
  double mean_overlap = 0.0;                    // fraction of b (Perram-Wertheim's)
  std::size_t rejected = 0;
};

double log_uniform(Random& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, rng.uniform());
}

void put(Particles& p, std::size_t k, const Ellipse& e) {
  p.x[k] = e.centre.x;
  p.y[k] = e.centre.y;
  p.angle[k] = e.angle;
  p.a[k] = e.a;
  p.b[k] = e.b;
}

// A random contact normal n (from i into j) and random orientations; j is placed so that its
// surface point with outward normal −n lies a target overlap δ behind i's point with outward
// normal n on the same line: the two normals coincide, so this is the pair's common normal
// [2.3] and its overlap is δ exactly. Pairs where the method then disagrees (none expected at
// these overlaps) are redrawn so that every benchmark sees the same well-posed set.
const PairSet& ellipse_pairs() {
  static const PairSet set = [] {
    PairSet s;
    Random rng(kSeed);
    const GeometryOptions opt;
    s.particles.resize(2 * kPairs);
    while (s.i.size() < kPairs) {
      Ellipse ei{{rng.uniform(0.0, kBox), rng.uniform(0.0, kBox)},
                 rng.uniform(0.0, std::numbers::pi),
                 kAlpha * kR,
                 kR};
      Ellipse ej{{0, 0}, rng.uniform(0.0, std::numbers::pi), kAlpha * kR, kR};
      const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const Vec2 n{std::cos(phi), std::sin(phi)};
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      const Vec2 xi = support_point(ei, n);
      ej.centre = xi - delta * n - support_point(ej, -n);  // ej.centre is 0 here
      double theta0 = kNaN, lambda0 = kNaN;
      const Contact2D cn = contact_common_normal(ei, ej, opt, &theta0);
      const Contact2D c = contact_perram_wertheim(ei, ej, opt, &lambda0);
      if (!cn.converged || !c.converged || !c.touching ||
          std::abs(cn.overlap - delta) > 1e-6 * delta) {
        ++s.rejected;
        continue;
      }
      // Warm starts: solve the previous step's configuration cold.
      Ellipse prev = ej;
      const double turn = rng.uniform(0.0, 2.0 * std::numbers::pi);
      prev.centre = prev.centre + kWarmShift * kR * Vec2{std::cos(turn), std::sin(turn)};
      prev.angle += kWarmShift * (rng.uniform() < 0.5 ? -1.0 : 1.0);
      double theta = kNaN, lambda_prev = kNaN;
      contact_common_normal(ei, prev, opt, &theta);
      contact_perram_wertheim(ei, prev, opt, &lambda_prev);
      put(s.particles, 2 * s.i.size(), ei);
      put(s.particles, 2 * s.i.size() + 1, ej);
      s.i.push_back(ei);
      s.j.push_back(ej);
      s.warm_theta.push_back(theta);
      s.warm_lambda.push_back(lambda_prev);
      s.rest_theta.push_back(theta0);
      s.rest_lambda.push_back(lambda0);
      s.mean_overlap += c.overlap / kR / kPairs;
    }
    return s;
  }();
  return set;
}

// Discs of the ellipses' minor semi-axis with the same overlap distribution.
const std::vector<Disc>& disc_pairs() {
  static const std::vector<Disc> set = [] {
    std::vector<Disc> d;
    Random rng(kSeed + 1);
    for (std::size_t k = 0; k < kPairs; ++k) {
      const Disc di{{rng.uniform(0.0, kBox), rng.uniform(0.0, kBox)}, kR};
      const double phi = rng.uniform(0.0, 2.0 * std::numbers::pi);
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      d.push_back(di);
      d.push_back({di.centre + (2.0 * kR - delta) * Vec2{std::cos(phi), std::sin(phi)}, kR});
    }
    return d;
  }();
  return set;
}

// Grains pressed into a long horizontal segment (inward normal +y) by a small overlap.
struct WallSet {
  std::vector<Ellipse> e;
  std::vector<Disc> d;
};
const Vec2 kSegP0{-1.0 * kBox, 0.0}, kSegP1{2.0 * kBox, 0.0}, kSegN{0.0, 1.0};

const WallSet& wall_set() {
  static const WallSet set = [] {
    WallSet s;
    Random rng(kSeed + 2);
    for (std::size_t k = 0; k < kPairs; ++k) {
      const double x = rng.uniform(0.0, kBox);
      const double delta = log_uniform(rng, kOverlapLo, kOverlapHi) * kR;
      Ellipse e{{x, 0.0}, rng.uniform(0.0, std::numbers::pi), kAlpha * kR, kR};
      e.centre.y = support(e, -kSegN) - delta;
      s.e.push_back(e);
      s.d.push_back({{x, kR - delta}, kR});
    }
    return s;
  }();
  return set;
}

void set_per_eval(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["per_eval"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

// Mean iterations and non-converged count over the set, outside the timed loop.
template <class Fn>
void set_quality(benchmark::State& state, Fn&& one) {
  double iterations = 0.0, failures = 0.0;
  for (std::size_t k = 0; k < kPairs; ++k) {
    const Contact2D c = one(k);
    iterations += c.iterations;
    failures += c.converged ? 0.0 : 1.0;
  }
  state.counters["iters"] = iterations / kPairs;
  state.counters["failed"] = failures;
}

void disc_disc(benchmark::State& state) {
  const std::vector<Disc>& d = disc_pairs();
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      Contact2D c = contact_disc_disc(d[2 * k], d[2 * k + 1]);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

// cold: NaN in, as for a new contact; warm: the previous step's solution; rest: this
// configuration's own solution, as for a pair that has not moved since the last step.
enum class Start { kCold, kWarm, kRest };

double start(Start how, const std::vector<double>& warm, const std::vector<double>& rest,
             std::size_t k) {
  return how == Start::kCold ? kNaN : how == Start::kWarm ? warm[k] : rest[k];
}

void ellipse_common_normal(benchmark::State& state, Start how) {
  const PairSet& s = ellipse_pairs();
  const GeometryOptions opt;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double theta = start(how, s.warm_theta, s.rest_theta, k);
      Contact2D c = contact_common_normal(s.i[k], s.j[k], opt, &theta);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(theta);
    }
  set_per_eval(state, kPairs);
  set_quality(state, [&](std::size_t k) {
    double theta = start(how, s.warm_theta, s.rest_theta, k);
    return contact_common_normal(s.i[k], s.j[k], opt, &theta);
  });
}

void ellipse_perram_wertheim(benchmark::State& state, Start how) {
  const PairSet& s = ellipse_pairs();
  const GeometryOptions opt;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double lambda = start(how, s.warm_lambda, s.rest_lambda, k);
      Contact2D c = contact_perram_wertheim(s.i[k], s.j[k], opt, &lambda);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(lambda);
    }
  set_per_eval(state, kPairs);
  set_quality(state, [&](std::size_t k) {
    double lambda = start(how, s.warm_lambda, s.rest_lambda, k);
    return contact_perram_wertheim(s.i[k], s.j[k], opt, &lambda);
  });
}

// The engine's own per-pair path (shape_kernels.h): gathers the grains from the structure of
// arrays, runs the separating-axis pre-test, falls back to Perram-Wertheim when the common
// normal fails. Warm-started, as for a contact that persists across steps.
void kernel_ellipse(benchmark::State& state, PairMethod method) {
  const PairSet& s = ellipse_pairs();
  const GeometryOptions opt;
  GeometryCounters count;
  const std::vector<double>& warm =
      method == PairMethod::kCommonNormal ? s.warm_theta : s.warm_lambda;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = warm[k];
      Contact2D c = EllipseKernel::pair(s.particles, 2 * k, 2 * k + 1, method, opt, &w, count);
      benchmark::DoNotOptimize(c);
      benchmark::DoNotOptimize(w);
    }
  set_per_eval(state, kPairs);
  state.counters["fallbacks_per_sweep"] =
      static_cast<double>(count.failures) / static_cast<double>(state.iterations());
}

void kernel_disc(benchmark::State& state) {
  const std::vector<Disc>& d = disc_pairs();
  Particles p;
  p.resize(d.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    p.x[k] = d[k].centre.x;
    p.y[k] = d[k].centre.y;
    p.a[k] = p.b[k] = d[k].r;
  }
  const GeometryOptions opt;
  GeometryCounters count;
  for (auto _ : state)
    for (std::size_t k = 0; k < kPairs; ++k) {
      double w = kNaN;
      Contact2D c =
          DiscKernel::pair(p, 2 * k, 2 * k + 1, PairMethod::kCommonNormal, opt, &w, count);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void ellipse_segment(benchmark::State& state) {
  const WallSet& s = wall_set();
  for (auto _ : state)
    for (const Ellipse& e : s.e) {
      Contact2D c = contact_segment(e, kSegP0, kSegP1, kSegN);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void disc_segment(benchmark::State& state) {
  const WallSet& s = wall_set();
  for (auto _ : state)
    for (const Disc& d : s.d) {
      Contact2D c = contact_disc_segment(d, kSegP0, kSegP1, kSegN);
      benchmark::DoNotOptimize(c);
    }
  set_per_eval(state, kPairs);
}

void register_all() {
  benchmark::RegisterBenchmark("pair/disc_disc", disc_disc);
  for (const auto& [how, tag] : {std::pair{Start::kCold, "cold"}, std::pair{Start::kWarm, "warm"},
                                 std::pair{Start::kRest, "rest"}}) {
    benchmark::RegisterBenchmark((std::string("pair/ellipse_common_normal_") + tag).c_str(),
                                 ellipse_common_normal, how);
    benchmark::RegisterBenchmark((std::string("pair/ellipse_perram_wertheim_") + tag).c_str(),
                                 ellipse_perram_wertheim, how);
  }
  benchmark::RegisterBenchmark("kernel/disc", kernel_disc);
  benchmark::RegisterBenchmark("kernel/ellipse_common_normal_warm", kernel_ellipse,
                               PairMethod::kCommonNormal);
  benchmark::RegisterBenchmark("kernel/ellipse_perram_wertheim_warm", kernel_ellipse,
                               PairMethod::kPerramWertheim);
  benchmark::RegisterBenchmark("wall/disc_segment", disc_segment);
  benchmark::RegisterBenchmark("wall/ellipse_segment", ellipse_segment);
}

std::string baseline(const std::string& name) {
  if (name.rfind("pair/", 0) == 0) return "pair/disc_disc";
  if (name.rfind("kernel/", 0) == 0) return "kernel/disc";
  if (name.rfind("wall/", 0) == 0) return "wall/disc_segment";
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

  const auto& s = mushy::dem::ellipse_pairs();
  std::printf(
      "contact sets: %zu pairs each, alpha = %g, b = %g m, overlaps log-uniform in "
      "[%g, %g] b (ellipse pairs: mean Perram-Wertheim overlap %.3g b, %zu draws "
      "rejected); warm = from the partner moved by %g b and %g rad, rest = unmoved\n",
      mushy::dem::kPairs, mushy::dem::kAlpha, mushy::dem::kR, mushy::dem::kOverlapLo,
      mushy::dem::kOverlapHi, s.mean_overlap, s.rejected, mushy::dem::kWarmShift,
      mushy::dem::kWarmShift);
  mushy::dem::register_all();
  mushy::bench::RatioReporter reporter("per_eval", mushy::dem::baseline, 1e9, "ns/eval",
                                       benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
