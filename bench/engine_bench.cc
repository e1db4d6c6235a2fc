// Grain-steps per second of Engine::run() on a packed box: N = 500, 2000, 10000 grains at
// ψ = 80 %, ellipses of α = 2 with either contact method, and discs; thesis contact
// parameters (models.md section 8), liquid drag on, mass scaling 1e8, safety 0.3. Each
// benchmark also reports the split of the step into neighbour / contact / liquid /
// integrate from IncrementStats::timings, as % of the wall time of run(), and the summary
// divides each ellipse cost per grain-step by that of discs at the same N in the same run.
// Rates are per CPU second of the (single) benchmark thread, Google Benchmark's default: on
// this shared machine the wall clock also counts the time other processes took the core.
//
//   build-bench/bin/engine_bench                                (3 interleaved repetitions)
//   build-bench/bin/engine_bench --benchmark_filter=/2000 --benchmark_repetitions=1
//
// The box is packed once per shape and N by Engine::pack() (not timed) and every benchmark
// starts from that packed state; the walls stay fixed, so the bed is at rest and the
// neighbour lists are seldom rebuilt (the stroke's rebuild cost is in run_default.sh's
// numbers, not here).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/engine2d/engine.h"

namespace mushy::dem {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kSolidFraction = 0.80;
constexpr double kAlpha = 2.0;
// The default case's magnet is 10 mm square for 500 grains; the box grows with N so that the
// grains keep the case's size (minor semi-axis 0.16 mm for ellipses).
constexpr double kSide500 = 0.01;
// Monodisperse discs at 80 % may take FIRE's full default budget (2e6 steps, ~10 min for
// 10000) to meet the force tolerance; a bed this close to balance is enough to time steps.
constexpr std::uint64_t kPackingMaxSteps = 20000;
// Grain-steps per benchmark iteration, so that an iteration lasts some tens of milliseconds.
constexpr std::uint64_t kGrainStepsPerIteration = 50000;

EngineParams params(GrainShape shape, PairMethod method, std::uint32_t n,
                    std::uint32_t threads = 1) {
  EngineParams p;
  p.threads = threads;
  p.seed = 1;
  p.shape = shape;
  p.count = n;
  p.solid_fraction = kSolidFraction;
  p.aspect_ratio = shape == GrainShape::kEllipse ? kAlpha : 1.0;
  p.density = 7860.0;  // 0.00786 g/mm³
  p.thickness = 1e-3;
  p.method = method;
  p.laws = {6.5e10, 1.5e10, 0.3, 0.3};  // 65 MN/mm, 15 MN/mm, 30 % of critical damping
  p.friction = 0.1;
  p.wall_friction = 0.1;
  p.liquid = LiquidKind::kDrag;
  p.liquid_density = 6900.0;  // 0.0069 g/mm³
  p.liquid_viscosity = 8e-3;  // 8 mPa s
  p.reynolds_limit = 1.0;
  p.safety = 0.3;
  p.mass_scaling = 1e8;
  return p;
}

std::vector<Vec2> box(double side) {
  return {{-side / 2, 0}, {side / 2, 0}, {side / 2, side}, {-side / 2, side}};
}

struct Packed {
  Particles grains;
  std::vector<Vec2> cavity;
  std::uint32_t contacts = 0;  // touching pairs of the packed state
};

// Packed once per shape and N (Perram-Wertheim is what pack() uses in any case).
const Packed& packed(GrainShape shape, std::uint32_t n) {
  static std::map<std::pair<GrainShape, std::uint32_t>, Packed> cache;
  const auto key = std::make_pair(shape, n);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Packed p;
  p.cavity = box(kSide500 * std::sqrt(n / 500.0));
  EngineParams q = params(shape, PairMethod::kPerramWertheim, n);
  q.packing_max_steps = kPackingMaxSteps;
  Engine e(q);
  const PackingResult r = e.pack(p.cavity);
  std::fprintf(stderr,
               "packed %u %s: %llu steps in %.1f s, converged %s, mean/max overlap %.2g/%.2g b, "
               "psi %.3f\n",
               n, shape == GrainShape::kEllipse ? "ellipses" : "discs",
               static_cast<unsigned long long>(r.steps), r.wall_time, r.converged ? "yes" : "no",
               r.mean_overlap, r.max_overlap, r.solid_fraction);
  p.grains = e.particles();
  p.contacts = e.measure().contacts;
  return cache.emplace(key, std::move(p)).first->second;
}

// One engine per benchmark, kept across the calls Google Benchmark makes while it sizes the
// iteration count, so that warm starts and contact histories are those of a running bed.
Engine& engine(const std::string& name, GrainShape shape, PairMethod method, std::uint32_t n,
               std::uint32_t threads) {
  static std::map<std::string, std::unique_ptr<Engine>> cache;
  auto& e = cache[name];
  if (!e) {
    const Packed& p = packed(shape, n);
    e = std::make_unique<Engine>(params(shape, method, n, threads));
    e->place(p.grains, p.cavity);
    e->run(5);  // the first steps fill the warm starts and the tangential springs
  }
  return *e;
}

void run_engine(benchmark::State& state, std::string name, GrainShape shape, PairMethod method,
                std::uint32_t n, std::uint32_t threads) {
  Engine& e = engine(name, shape, method, n, threads);
  const std::uint64_t steps = std::max<std::uint64_t>(1, kGrainStepsPerIteration / n);
  Timings sum;
  double wall = 0.0;
  std::uint64_t evaluations = 0, failures = 0, total_steps = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const IncrementStats s = e.run(steps);
    wall += std::chrono::duration<double>(Clock::now() - t0).count();
    sum.neighbour += s.timings.neighbour;
    sum.contact += s.timings.contact;
    sum.liquid += s.timings.liquid;
    sum.integrate += s.timings.integrate;
    evaluations += s.geometry.evaluations;
    failures += s.geometry.failures;
    total_steps += s.steps;
    benchmark::DoNotOptimize(s);
  }
  const double grain_steps = static_cast<double>(n) * static_cast<double>(steps);
  using C = benchmark::Counter;
  state.counters["grain_steps_per_s"] = C(grain_steps, C::kIsIterationInvariantRate);
  state.counters["per_grain_step"] = C(grain_steps, C::kIsIterationInvariantRate | C::kInvert);
  state.counters["per_step"] =
      C(static_cast<double>(steps), C::kIsIterationInvariantRate | C::kInvert);
  // Shares of run()'s wall time, in per cent (the engine times its phases by the wall clock).
  state.counters["neighbour_pct"] = 100.0 * sum.neighbour / wall;
  state.counters["contact_pct"] = 100.0 * sum.contact / wall;
  state.counters["liquid_pct"] = 100.0 * sum.liquid / wall;
  state.counters["integrate_pct"] = 100.0 * sum.integrate / wall;
  state.counters["other_pct"] =
      100.0 * (1.0 - (sum.neighbour + sum.contact + sum.liquid + sum.integrate) / wall);
  state.counters["evals_per_grain"] =
      static_cast<double>(evaluations) / (static_cast<double>(n) * total_steps);
  state.counters["fallbacks"] = static_cast<double>(failures);
  // Coordination of the packed state and after the runs (touching pairs x 2 / N).
  state.counters["z_packed"] = 2.0 * packed(shape, n).contacts / n;
  state.counters["z_now"] = 2.0 * e.measure().contacts / n;
}

std::string method_name(PairMethod m) {
  return m == PairMethod::kCommonNormal ? "common_normal" : "perram_wertheim";
}

void register_all() {
  for (std::uint32_t n : {500u, 2000u, 10000u}) {
    const std::string disc = "engine/disc/" + std::to_string(n);
    benchmark::RegisterBenchmark(disc.c_str(), run_engine, disc, GrainShape::kDisc,
                                 PairMethod::kPerramWertheim, n, 1u)
        ->Unit(benchmark::kMillisecond);
    for (PairMethod m : {PairMethod::kCommonNormal, PairMethod::kPerramWertheim}) {
      const std::string name = "engine/ellipse_" + method_name(m) + "/" + std::to_string(n);
      benchmark::RegisterBenchmark(name.c_str(), run_engine, name, GrainShape::kEllipse, m, n, 1u)
          ->Unit(benchmark::kMillisecond);
    }
  }
  // run.threads: the same beds on 1 and 2 threads, timed by the wall clock (the CPU time of the
  // calling thread alone would flatter the threaded runs).
  for (std::uint32_t n : {500u, 10000u})
    for (GrainShape shape : {GrainShape::kEllipse, GrainShape::kDisc})
      for (std::uint32_t t : {1u, 2u}) {
        const std::string name = std::string("threads/") +
                                 (shape == GrainShape::kDisc ? "disc" : "ellipse") + "/" +
                                 std::to_string(n) + "/t" + std::to_string(t);
        benchmark::RegisterBenchmark(name.c_str(), run_engine, name, shape,
                                     PairMethod::kCommonNormal, n, t)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
}

// engine/<shape>/<N> -> engine/disc/<N>; threads/<shape>/<N>/t<k> -> threads/<shape>/<N>/t1
std::string baseline(const std::string& name) {
  if (name.starts_with("threads/")) return name.substr(0, name.rfind("/t")) + "/t1";
  const auto slash = name.rfind('/');
  return slash == std::string::npos ? "" : "engine/disc" + name.substr(slash);
}

}  // namespace
}  // namespace mushy::dem

int main(int argc, char** argv) {
  std::vector<std::string> defaults{"--benchmark_repetitions=3",
                                    "--benchmark_enable_random_interleaving=true",
                                    "--benchmark_min_time=0.3"};
  std::vector<char*> args = mushy::bench::with_default_flags(argc, argv, defaults);
  int n = static_cast<int>(args.size()) - 1;
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  mushy::dem::register_all();
  mushy::bench::RatioReporter reporter("per_grain_step", mushy::dem::baseline, 1e6, "us/grain-step",
                                       benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
