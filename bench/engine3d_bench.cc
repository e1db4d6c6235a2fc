// Grain-steps per second of the 3D sphere engine under compression between two flat dies:
// N = 10³, 10⁴, 10⁵ spheres on a close-packed lattice (spacing 2r, every neighbour just
// touching, ψ ≈ 0.74 in the bulk) inside a cylindrical side wall (a revolved profile: an
// unconfined column of cohesionless grains just spreads sideways and loses its contacts), both
// dies touching the column, the upper one moving down at a strain rate of 2/s (pre-compressed
// by ~0.6 % before timing, not timed), thesis contact parameters (models.md section 8),
// friction 0.1, 30 % of critical damping, liquid drag on, mass scaling 1e8, safety 0.3.
//
// Counters: grain_steps/s (per CPU second of the single thread), ns per grain-step, bytes per
// grain (particle state + neighbour lists, Engine3D::memory_bytes()), contacts per grain (each
// pair counted once) and the split of the step. Linear growth shows as constant ns/grain-step
// (or ns per contact) and bytes/grain across N.
//
// BM_Upset{Thesis,Dense}{Spheroids,Spheres}/N: grains packed by pack_cylinder in a cylinder of
// height = diameter (minor semi-axis r = 1.6e-4 m), then upset: the upper die comes down at a
// strain rate of 10/s (pre-compressed by 2 % first; packing and pre-compression not timed, each
// iteration restarts from that state). Thesis: N = 921 at ψ = 40 %, HCP quench, the side wall
// moving out to keep the volume (chapter 4). Dense: ψ = 60 %, grow-and-relax, side wall fixed
// (a loaded packing), N = 921, 10⁴, 10⁵ (10⁵: its packing is slow, est. over 20 minutes).
// Spheroids of α = 1.67 (Perram–Wertheim, warm-started) and, in the same code and scene,
// spheres (α = 1): the ratio of ns/grain_step is the cost of the shape in the whole step.
// Extra counters: pair_evals/grain_step (pairs past the bounding spheres), failures (pair
// methods, their fallback, iterative walls).
//
//   build-bench/bin/engine3d_bench
//   build-bench/bin/engine3d_bench --benchmark_filter=/1000
//   build-bench/bin/engine3d_bench --benchmark_filter='Upset.*/921$'
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "dem_service/engine3d/engine3d.h"
#include "dem_service/engine3d/hcp_lattice.h"

namespace mushy::dem3d {
namespace {

constexpr double kR = 1.6e-4;
constexpr double kStrainRate = 2.0;        // 1/s, of the upper die over the column's height
constexpr std::uint64_t kPreSteps = 3000;  // compression before timing
constexpr std::uint64_t kGrainStepsPerIteration = 200000;

Engine3DParams params() {
  Engine3DParams p;
  p.density = 7860.0;
  p.laws = {6.5e10, 1.5e10, 0.3, 0.3};
  p.friction = 0.1;
  p.wall_friction = 0.1;
  p.liquid = LiquidKind3D::kDrag;
  p.liquid_viscosity = 8e-3;
  p.mass_scaling = 1e8;
  p.safety = 0.3;
  return p;
}

// A column of height ≈ 2 × diameter holding n lattice sites.
std::unique_ptr<SphereEngine> column(std::size_t n) {
  const double d = 2.0 * kR;  // every neighbour just touching
  // HCP holds √2 / d³ sites per volume: πR²·4R·√2/d³ = n.
  double radius = std::cbrt(n * d * d * d / (4.0 * std::numbers::pi * std::sqrt(2.0)));
  std::vector<Vec3> sites;
  for (;; radius *= 1.01) {
    sites = hcp_sites(d, radius, 0.0, 4.0 * radius);
    if (sites.size() >= n) break;
  }
  sites.resize(n);
  Particles3D g;
  g.resize(n);
  Random rng(1);
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    g.set_position(i, sites[i]);
    g.set_orientation(i, random_orientation(rng));
    g.a[i] = g.b[i] = kR;
    lo = std::min(lo, sites[i].z);
    hi = std::max(hi, sites[i].z);
  }
  auto e = std::make_unique<SphereEngine>(params());
  e->set_dies(lo - 0.999 * kR, hi + 0.999 * kR);
  // A cylindrical side wall: an unconfined column of cohesionless grains just spreads.
  e->set_profile({{radius + kR, lo - 2 * kR}, {radius + kR, hi + 2 * kR}});
  e->place(g);
  // Compress first (not timed) so that every N is timed in a loaded state: 3000 steps at the
  // strain rate, ~0.6 % of the height.
  const double span = kPreSteps * e->time_step();
  e->advance_dies(e->dies().lower(), e->dies().upper() - kStrainRate * (hi - lo) * span, span);
  return e;
}

void BM_CompressColumn(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  static std::map<std::size_t, std::unique_ptr<SphereEngine>> cache;
  auto& e = cache[n];
  if (!e) e = column(n);
  const std::uint64_t steps = std::max<std::uint64_t>(2, kGrainStepsPerIteration / n);
  const double span = static_cast<double>(steps) * e->time_step();
  std::uint64_t grain_steps = 0;
  Timings3D t;
  for (auto _ : state) {
    const double lower = e->dies().lower(), upper = e->dies().upper();
    const double speed = kStrainRate * (upper - lower);
    const IncrementStats3D s = e->advance_dies(lower, upper - speed * span, span);
    grain_steps += s.steps * n;
    t.neighbour += s.timings.neighbour;
    t.contact += s.timings.contact;
    t.integrate += s.timings.integrate + s.timings.liquid;
    t.total += s.timings.total;
  }
  state.counters["grain_steps/s"] =
      benchmark::Counter(static_cast<double>(grain_steps), benchmark::Counter::kIsRate);
  state.counters["ns/grain_step"] =
      benchmark::Counter(static_cast<double>(grain_steps) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["bytes/grain"] = static_cast<double>(e->memory_bytes()) / static_cast<double>(n);
  state.counters["contacts/grain"] =
      static_cast<double>(e->measure().contacts) / static_cast<double>(n);
  state.counters["%neighbour"] = 100.0 * t.neighbour / t.total;
  state.counters["%contact"] = 100.0 * t.contact / t.total;
  state.counters["%integrate"] = 100.0 * t.integrate / t.total;
}
BENCHMARK(BM_CompressColumn)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

constexpr double kUpsetRate = 10.0;  // 1/s
constexpr double kAlphaThesis = 1.67;
constexpr double kPreStrain = 0.02;

// The two scenes of the packed-cylinder benchmarks.
// kThesis: ψ = 40 %, HCP quench (spec section 5), the side wall moving out to keep the cavity's
//   volume (the capsule's interface): the grains rearrange with few contacts, as in chapter 4.
// kDense: ψ = 60 %, grow-and-relax (random orientations), the side wall fixed (confined
//   compression): a loaded packing with several contacts per grain.
enum class Scene { kThesis, kDense };

// Upper die down at kUpsetRate over `span`; the side wall out to keep the volume, or fixed.
template <class Engine>
IncrementStats3D upset(Engine& e, double span, Scene scene) {
  const double lower = e.dies().lower(), upper = e.dies().upper();
  const double h = upper - lower, h1 = h * (1.0 - kUpsetRate * span);
  if (scene == Scene::kDense) return e.advance_dies(lower, lower + h1, span);
  const double r1 = e.profile().node(0).x * std::sqrt(h / h1);
  const std::vector<Vec2> wall{{r1, e.profile().node(0).y}, {r1, e.profile().node(1).y}};
  return e.advance({{lower, lower + h1}}, &wall, span);
}

// n grains of aspect α packed in a cylinder of height = diameter, pre-compressed by 2 %.
template <class Engine>
std::unique_ptr<Engine> packed_cylinder(std::size_t n, double alpha, Scene scene) {
  Engine3DParams p = params();
  p.count = static_cast<std::uint32_t>(n);
  p.solid_fraction = scene == Scene::kThesis ? 0.4 : 0.6;
  p.packing = scene == Scene::kThesis ? PackingMethod3D::kHcpQuench : PackingMethod3D::kGrowRelax;
  p.aspect_ratio = alpha;
  p.packing_max_steps = 50000;
  // ψ 2πR³ = n (4/3) π α r³.
  const double radius = std::cbrt(n * 4.0 / 3.0 * alpha * kR * kR * kR / (2.0 * p.solid_fraction));
  auto e = std::make_unique<Engine>(p);
  e->pack_cylinder(radius, 2.0 * radius);
  upset(*e, kPreStrain / kUpsetRate, scene);
  return e;
}

// Every iteration restarts from the pre-compressed state (not timed), so both kernels and all
// repetitions time the same window of the stroke.
template <class Engine>
void BM_UpsetPacked(benchmark::State& state, double alpha, Scene scene) {
  const auto n = static_cast<std::size_t>(state.range(0));
  static std::map<std::pair<std::size_t, Scene>, std::unique_ptr<Engine>> cache;
  auto& e = cache[{n, scene}];
  if (!e) e = packed_cylinder<Engine>(n, alpha, scene);
  const typename Engine::State start = e->save();
  const std::uint64_t steps = std::max<std::uint64_t>(2, kGrainStepsPerIteration / n);
  const double span = static_cast<double>(steps) * e->time_step();
  std::uint64_t grain_steps = 0, evaluations = 0, failures = 0;
  Timings3D t;
  for (auto _ : state) {
    state.PauseTiming();
    e->restore(start);
    state.ResumeTiming();
    const IncrementStats3D s = upset(*e, span, scene);
    grain_steps += s.steps * n;
    evaluations += s.geometry.evaluations;
    failures += s.geometry.failures + s.geometry.fallback_failures + s.geometry.wall_failures;
    t.neighbour += s.timings.neighbour;
    t.contact += s.timings.contact;
    t.integrate += s.timings.integrate + s.timings.liquid;
    t.total += s.timings.total;
  }
  state.counters["grain_steps/s"] =
      benchmark::Counter(static_cast<double>(grain_steps), benchmark::Counter::kIsRate);
  state.counters["ns/grain_step"] =
      benchmark::Counter(static_cast<double>(grain_steps) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["bytes/grain"] = static_cast<double>(e->memory_bytes()) / static_cast<double>(n);
  state.counters["contacts/grain"] =
      static_cast<double>(e->measure().contacts) / static_cast<double>(n);
  state.counters["pair_evals/grain_step"] =
      static_cast<double>(evaluations) /
      static_cast<double>(std::max<std::uint64_t>(1, grain_steps));
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["%neighbour"] = 100.0 * t.neighbour / t.total;
  state.counters["%contact"] = 100.0 * t.contact / t.total;
  state.counters["%integrate"] = 100.0 * t.integrate / t.total;
  e->restore(start);
}
void BM_UpsetThesisSpheroids(benchmark::State& state) {
  BM_UpsetPacked<SpheroidEngine>(state, kAlphaThesis, Scene::kThesis);
}
void BM_UpsetThesisSpheres(benchmark::State& state) {
  BM_UpsetPacked<SphereEngine>(state, 1.0, Scene::kThesis);
}
void BM_UpsetDenseSpheroids(benchmark::State& state) {
  BM_UpsetPacked<SpheroidEngine>(state, kAlphaThesis, Scene::kDense);
}
void BM_UpsetDenseSpheres(benchmark::State& state) {
  BM_UpsetPacked<SphereEngine>(state, 1.0, Scene::kDense);
}
BENCHMARK(BM_UpsetThesisSpheroids)->Arg(921)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UpsetThesisSpheres)->Arg(921)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UpsetDenseSpheroids)->Arg(921)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UpsetDenseSpheres)->Arg(921)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace mushy::dem3d

BENCHMARK_MAIN();
