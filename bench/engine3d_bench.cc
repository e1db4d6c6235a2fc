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
// lattice/{spheroid_capsule,spheroid_centre_line,sphere}/N, N = 10³, 10⁴, 10⁵ (the default
// filter): columns built without relaxation. Spheroids (α = 1.67) on HCP sites of spacing
// 2.55 b (ψ ≈ 0.60), orientations drawn at random and redrawn (up to 40 times) while a grain
// overlaps an already placed neighbour, so the column starts with slight overlaps (max 0.22 b,
// 0.27 b, 0.30 b); dies and a fixed side wall touching it; 200 steps of compression at 10/s not
// timed, then the timed window at 10/s, each iteration from the same state. Spheres: column()
// above, same rate. spheroid_capsule = SpheroidKernel (capsule pre-tests for pairs and frustum
// walls), spheroid_centre_line = the original centre-line test only, side by side in one run.
// ns/grain_step here is the engine's own step timer (wall clock); the summary gives ratios to
// N = 10³ and capsule / centre-line, bytes per grain (Engine3D::memory_bytes()), contacts per
// grain, and the fraction of pairs past the bounding spheres that prove_apart() rejects.
//
//   build-bench/bin/engine3d_bench                      (lattice only, 3 interleaved reps)
//   build-bench/bin/engine3d_bench --benchmark_filter=/1000
//   build-bench/bin/engine3d_bench --benchmark_filter='Upset.*/921$'
//
// Measured 2026-12-14, build-h3 (Release, -DMUSHY_BENCH=ON), shared 2-core machine with other
// builds running (3.4 min for the whole default run): build-h3/bin/engine3d_bench
//   variant               N       ns/g-step  M g-steps/s  vs 10³  B/grain  vs 10³  contacts/g
//   spheroid_capsule      1000      599        1.67        1.00     1073    1.00     0.12
//   spheroid_capsule      10000     910        1.10        1.52     1515    1.41     0.29
//   spheroid_capsule      100000   1044        0.96        1.74     1252    1.17     0.40
//   spheroid_centre_line  1000      860        1.16        1.00     1073    1.00     0.12
//   spheroid_centre_line  10000    1046        0.96        1.22     1515    1.41     0.29
//   spheroid_centre_line  100000   1557        0.64        1.81     1252    1.17     0.40
//   sphere                1000       71       14.2         1.00     1074    1.00     0.49
//   sphere                10000     231        4.33        3.28      887    0.83     1.28
//   sphere                100000    305        3.27        4.33     1252    1.17     3.76
// capsule / centre-line: 0.70, 0.87, 0.67 (an earlier run under heavier load, before touching
// pairs skipped the capsule test: 0.78, 0.97, 0.94); prove_apart rejects 86 %, 80 %, 76 % of the
// pairs past the bounding spheres. Memory per grain stays flat (linear total). Time per
// grain-step grows with N here, together with the contacts per grain (small columns are mostly
// surface: 0.12 → 0.40 contacts per spheroid, 0.49 → 3.8 per sphere) and the cache footprint,
// so these columns do not isolate the N-dependence at equal contact density.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/engine/shapes3d/capsule_bound.h"
#include "dem_service/engine3d/engine3d.h"
#include "dem_service/engine3d/engine3d_impl.h"  // the centre-line-only spheroid engine below
#include "dem_service/engine3d/hcp_lattice.h"

namespace mushy::dem3d {
// The spheroid engine with only the original centre-line pre-test, for the side-by-side runs.
template class Engine3D<SpheroidKernelCentreLine>;
}  // namespace mushy::dem3d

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
void BM_UpsetThesisSpheroidsCentreLine(benchmark::State& state) {
  BM_UpsetPacked<Engine3D<SpheroidKernelCentreLine>>(state, kAlphaThesis, Scene::kThesis);
}
BENCHMARK(BM_UpsetThesisSpheroidsCentreLine)->Arg(921)->Unit(benchmark::kMillisecond);
// 10⁵ dense by grow-and-relax packs for over 20 minutes: the scaling is measured on the lattice.
BENCHMARK(BM_UpsetDenseSpheroids)->Arg(921)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_UpsetDenseSpheres)->Arg(921)->Arg(10000)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- lattice columns, 10³–10⁵

constexpr double kLatticeSpacing = 2.55;  // of the HCP sites, in b
constexpr int kOrientationTries = 40;
constexpr double kLatticeRate = 10.0;            // 1/s
constexpr std::uint64_t kLatticePreSteps = 200;  // not timed

struct Lattice {
  Particles3D grains;
  double lower = 0.0, upper = 0.0, radius = 0.0;
  double max_overlap = 0.0;  // fraction of b, left by the orientation draws
};

// n spheroids (a = α b) on HCP sites of spacing kLatticeSpacing b in a column of height ≈ 2 ×
// diameter, orientations drawn at random; a grain that overlaps an already placed neighbour is
// redrawn (up to kOrientationTries, keeping the least overlapping draw), so the column starts
// at rest with at most slight overlaps: no relaxation. Dies and side wall touch the column.
std::map<std::size_t, Lattice>& lattice_cache() {
  static std::map<std::size_t, Lattice> cache;
  return cache;
}
const Lattice& spheroid_lattice(std::size_t n, double alpha) {
  auto& cache = lattice_cache();
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const double b = kR, a = alpha * kR, d = kLatticeSpacing * b;
  double radius = std::cbrt(n * d * d * d / (4.0 * std::numbers::pi * std::sqrt(2.0)));
  std::vector<Vec3> sites;
  for (;; radius *= 1.01) {
    sites = hcp_sites(d, radius, 0.0, 4.0 * radius);
    if (sites.size() >= n) break;
  }
  sites.resize(n);
  Lattice l;
  Particles3D& g = l.grains;
  g.resize(n);
  Random rng(2);
  const double cell = 2.0 * a;
  auto key = [&](Vec3 c, int dx, int dy, int dz) {
    const auto ix = static_cast<std::int64_t>(std::floor(c.x / cell)) + dx;
    const auto iy = static_cast<std::int64_t>(std::floor(c.y / cell)) + dy;
    const auto iz = static_cast<std::int64_t>(std::floor(c.z / cell)) + dz;
    return (ix * 1000003 + iy) * 1000003 + iz;
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  const dem::GeometryOptions opt;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = sites[i];
    std::vector<dem::Spheroid> near;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto cellit = grid.find(key(c, dx, dy, dz));
          if (cellit == grid.end()) continue;
          for (const std::uint32_t j : cellit->second)
            if (norm(g.position(j) - c) < 2.0 * a) near.push_back(SpheroidKernel::spheroid(g, j));
        }
    Quat best;
    double best_overlap = 1e300;
    for (int k = 0; k < kOrientationTries && best_overlap > 0.0; ++k) {
      const Quat q = random_orientation(rng);
      const dem::Spheroid si{c, to_quaternion(q), a, b};
      double worst = 0.0;
      for (const dem::Spheroid& sj : near) {
        if (dem::prove_apart(si, sj).apart) continue;
        double lambda = std::nan("");
        worst = std::max(worst, dem::contact_perram_wertheim(si, sj, opt, &lambda).overlap);
      }
      if (worst < best_overlap) {
        best_overlap = worst;
        best = q;
      }
    }
    l.max_overlap = std::max(l.max_overlap, best_overlap / b);
    g.set_position(i, c);
    g.set_orientation(i, best);
    g.a[i] = a;
    g.b[i] = b;
    grid[key(c, 0, 0, 0)].push_back(static_cast<std::uint32_t>(i));
  }
  l.lower = 1e300;
  l.upper = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    const dem::Spheroid s = SpheroidKernel::spheroid(g, i);
    const double hz = dem::support(s, {0, 0, 1});
    l.lower = std::min(l.lower, s.centre.z - hz);
    l.upper = std::max(l.upper, s.centre.z + hz);
    const double rho = std::hypot(s.centre.x, s.centre.y);
    const Vec3 radial = rho > 0 ? Vec3{s.centre.x / rho, s.centre.y / rho, 0} : Vec3{1, 0, 0};
    l.radius = std::max(l.radius, rho + dem::support(s, radial));
  }
  return cache.emplace(n, std::move(l)).first->second;
}

// A column's engine: dies and the (fixed) side wall touching it, pre-compressed by
// kLatticePreSteps at kLatticeRate (not timed).
template <class Engine>
std::unique_ptr<Engine> lattice_column(std::size_t n) {
  const Lattice& l = spheroid_lattice(n, kAlphaThesis);
  auto e = std::make_unique<Engine>(params());
  e->set_dies(l.lower, l.upper);
  e->set_profile({{l.radius, l.lower - 4 * kR}, {l.radius, l.upper + 4 * kR}});
  e->place(l.grains);
  const double span = kLatticePreSteps * e->time_step();
  e->advance_dies(l.lower, l.upper - kLatticeRate * (l.upper - l.lower) * span, span);
  return e;
}

struct LatticeSample {
  std::vector<double> ns_per_grain_step;  // one per repetition
  double bytes_per_grain = 0.0, contacts_per_grain = 0.0, pretest_rejects = 0.0;
};
std::map<std::pair<std::string, std::size_t>, LatticeSample>& lattice_samples() {
  static std::map<std::pair<std::string, std::size_t>, LatticeSample> m;
  return m;
}

// Fraction of the listed pairs past the bounding spheres that the capsule pre-test proves apart
// (on the current state).
template <class Engine>
double pretest_rejects(const Engine& e) {
  const Particles3D& p = e.particles();
  std::size_t past = 0, rejected = 0;
  for (const PairEntry3D& pe : e.neighbours().pairs()) {
    const double reach = p.bounding_radius(pe.i) + p.bounding_radius(pe.j);
    if (norm2(p.position(pe.j) - p.position(pe.i)) >= reach * reach) continue;
    ++past;
    rejected +=
        dem::prove_apart(SpheroidKernel::spheroid(p, pe.i), SpheroidKernel::spheroid(p, pe.j))
            .apart;
  }
  return past ? static_cast<double>(rejected) / static_cast<double>(past) : 0.0;
}

// Each iteration restarts from the pre-compressed state and times the same window.
template <class Engine>
void lattice_benchmark(benchmark::State& state, std::string variant, std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Engine>> cache;
  auto& e = cache[n];
  if (!e) e = lattice_column<Engine>(n);
  const typename Engine::State start = e->save();
  const std::uint64_t steps = std::max<std::uint64_t>(2, kGrainStepsPerIteration / n);
  const double span = static_cast<double>(steps) * e->time_step();
  std::uint64_t grain_steps = 0;
  double total = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    e->restore(start);
    state.ResumeTiming();
    const double lower = e->dies().lower(), upper = e->dies().upper();
    const IncrementStats3D s =
        e->advance_dies(lower, upper - kLatticeRate * (upper - lower) * span, span);
    grain_steps += s.steps * n;
    total += s.timings.total;
  }
  const double ns = 1e9 * total / static_cast<double>(grain_steps);
  state.counters["grain_steps/s"] =
      benchmark::Counter(static_cast<double>(grain_steps), benchmark::Counter::kIsRate);
  state.counters["ns/grain_step"] = ns;
  LatticeSample& sample = lattice_samples()[{variant, n}];
  sample.ns_per_grain_step.push_back(ns);
  sample.bytes_per_grain = static_cast<double>(e->memory_bytes()) / static_cast<double>(n);
  sample.contacts_per_grain = static_cast<double>(e->measure().contacts) / static_cast<double>(n);
  state.counters["bytes/grain"] = sample.bytes_per_grain;
  state.counters["contacts/grain"] = sample.contacts_per_grain;
  if constexpr (!std::is_same_v<Engine, SphereEngine>) {
    sample.pretest_rejects = pretest_rejects(*e);
    state.counters["capsule_rejects"] = sample.pretest_rejects;
  }
  e->restore(start);
}

// Spheres in the same column code: HCP spacing 2r (column() above), same rate and window.
void lattice_spheres(benchmark::State& state, std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<SphereEngine>> cache;
  auto& e = cache[n];
  if (!e) e = column(n);
  const SphereEngine::State start = e->save();
  const std::uint64_t steps = std::max<std::uint64_t>(2, kGrainStepsPerIteration / n);
  const double span = static_cast<double>(steps) * e->time_step();
  std::uint64_t grain_steps = 0;
  double total = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    e->restore(start);
    state.ResumeTiming();
    const double lower = e->dies().lower(), upper = e->dies().upper();
    const IncrementStats3D s =
        e->advance_dies(lower, upper - kLatticeRate * (upper - lower) * span, span);
    grain_steps += s.steps * n;
    total += s.timings.total;
  }
  const double ns = 1e9 * total / static_cast<double>(grain_steps);
  state.counters["ns/grain_step"] = ns;
  LatticeSample& sample = lattice_samples()[{"sphere", n}];
  sample.ns_per_grain_step.push_back(ns);
  sample.bytes_per_grain = static_cast<double>(e->memory_bytes()) / static_cast<double>(n);
  sample.contacts_per_grain = static_cast<double>(e->measure().contacts) / static_cast<double>(n);
  state.counters["bytes/grain"] = sample.bytes_per_grain;
  state.counters["contacts/grain"] = sample.contacts_per_grain;
  e->restore(start);
}

constexpr std::size_t kSizes[] = {1000, 10000, 100000};

void register_lattice() {
  for (const std::size_t n : kSizes) {
    const std::string tag = "/" + std::to_string(n);
    benchmark::RegisterBenchmark(("lattice/spheroid_capsule" + tag).c_str(),
                                 lattice_benchmark<SpheroidEngine>, "spheroid_capsule", n)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("lattice/spheroid_centre_line" + tag).c_str(),
                                 lattice_benchmark<Engine3D<SpheroidKernelCentreLine>>,
                                 "spheroid_centre_line", n)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("lattice/sphere" + tag).c_str(), lattice_spheres, n)
        ->Unit(benchmark::kMillisecond);
  }
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size();
  return k == 0 ? 0.0 : (k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]));
}

void print_lattice_summary() {
  auto& m = lattice_samples();
  if (m.empty()) return;
  std::printf(
      "\nLattice columns (HCP spacing %.2f b for spheroids, alpha %.2f, 2 r for spheres), "
      "compressed at %.0f/s, medians over repetitions; ratios within this run:\n",
      kLatticeSpacing, kAlphaThesis, kLatticeRate);
  std::printf("%-22s %7s %10s %10s %8s %9s %8s %9s %8s %8s\n", "variant", "N", "ns/g-step",
              "Mg-step/s", "vs 1e3", "B/grain", "vs 1e3", "contacts", "capsule/", "rejects");
  std::printf("%-22s %7s %10s %10s %8s %9s %8s %9s %8s %8s\n", "", "", "", "", "", "", "", "/grain",
              "centre", "");
  for (const char* variant : {"spheroid_capsule", "spheroid_centre_line", "sphere"})
    for (const std::size_t n : kSizes) {
      const auto it = m.find({variant, n});
      if (it == m.end()) continue;
      const double ns = median(it->second.ns_per_grain_step);
      const auto base = m.find({variant, kSizes[0]});
      const double ns0 = base != m.end() ? median(base->second.ns_per_grain_step) : 0.0;
      const double b0 = base != m.end() ? base->second.bytes_per_grain : 0.0;
      const auto other = m.find({"spheroid_centre_line", n});
      const double speed = std::string(variant) == "spheroid_capsule" && other != m.end()
                               ? ns / median(other->second.ns_per_grain_step)
                               : 0.0;
      std::printf("%-22s %7zu %10.1f %10.3f %8.3f %9.0f %8.3f %9.2f %8.3f %8.3f\n", variant, n, ns,
                  1e3 / ns, ns0 > 0 ? ns / ns0 : 0.0, it->second.bytes_per_grain,
                  b0 > 0 ? it->second.bytes_per_grain / b0 : 0.0, it->second.contacts_per_grain,
                  speed, it->second.pretest_rejects);
    }
  for (const std::size_t n : kSizes) {
    const auto it = lattice_cache().find(n);
    if (it != lattice_cache().end())
      std::printf("spheroid lattice %zu: max initial overlap %.4f b\n", n, it->second.max_overlap);
  }
  std::fflush(stdout);
}

std::string baseline(const std::string& name) {
  const auto slash = name.rfind('/');
  if (name.rfind("lattice/spheroid_capsule", 0) == 0)
    return "lattice/spheroid_centre_line" + name.substr(slash);
  if (name.rfind("lattice/spheroid_centre_line", 0) == 0)
    return "lattice/sphere" + name.substr(slash);
  if (name.rfind("BM_UpsetThesisSpheroids", 0) == 0) return "BM_UpsetThesisSpheroidsCentreLine";
  return "";
}

}  // namespace
}  // namespace mushy::dem3d

int main(int argc, char** argv) {
  std::vector<std::string> defaults{"--benchmark_repetitions=3",
                                    "--benchmark_enable_random_interleaving=true",
                                    "--benchmark_min_time=0.3", "--benchmark_filter=lattice"};
  std::vector<char*> args = mushy::bench::with_default_flags(argc, argv, defaults);
  int n = static_cast<int>(args.size()) - 1;
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  mushy::dem3d::register_lattice();
  mushy::bench::RatioReporter reporter("ns/grain_step", mushy::dem3d::baseline, 1.0,
                                       "ns/grain-step", benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  mushy::dem3d::print_lattice_summary();
  benchmark::Shutdown();
  return 0;
}
