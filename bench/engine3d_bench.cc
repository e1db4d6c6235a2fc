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
//
// scaling/{sphere,spheroid}/N (--benchmark_filter=scaling/): the same columns (aspect height =
// 2 x diameter at every N), shrunk affinely by 0.5 % (spheres) / 2 % (spheroids) so every
// lattice contact starts loaded, walls touching, then compressed at 10/s in untimed chunks of
// 100 steps until >= 3.0 (spheres) / 0.3 (spheroids) contacts per grain; 200 timed steps at
// 10/s, thread CPU time. Measured 2026-12-14, build-h6 (Release), shared machine at load ~3.7 on
// 2 cores (so +-10 %), neighbour list built grain by grain (no global sort; results
// bit-identical to the sorted build, checked on checkpoint files):
//   build-h6/bin/engine3d_bench --benchmark_filter=scaling/ --benchmark_repetitions=2  (2.4 min)
//   shape     N       ns/g-step vs 1e3  ns/eval vs 1e3  ns/pair  contacts/g evals/g-step  B/grain
//   sphere    1000      244     1.00     79.7   1.00     48.3     3.02       3.07        1074
//   sphere    10000     291     1.19     90.5   1.14     52.2     3.02       3.21         887
//   sphere    100000    373     1.53     90.6   1.14     64.3     3.81       4.11        1252
//   spheroid  1000      892     1.00    193     1.00    137       0.31       4.62        1073
//   spheroid  10000    1063     1.19    182     0.94    135       0.62       5.84        1515
//   spheroid  100000   1244     1.39    199     1.03    147       0.85       6.25        1259
// Neighbour rebuilds per 1000 steps: spheres 0, 30, 30; spheroids 5, 50, 50 (the top die moves
// at rate x height, so a taller column at the same strain rate rebuilds more often); the
// neighbour phase is 1-4 % of the step (6-7 % with the old global sort of the pair list). Per
// contact evaluation the cost is flat to within ~15 %; the rise per grain-step at 10^5 follows
// the evaluations per grain (+34 % spheres, +35 % spheroids: the big column keeps its interior
// loaded, the small one is mostly surface). Memory per grain is flat: the engine is linear.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/engine3d/engine3d.h"
#include "dem_service/engine3d/engine3d_impl.h"  // the centre-line-only spheroid engine below
#include "dem_service/engine3d/hcp_lattice.h"
#include "dem_service/shapes/3d/capsule_bound.h"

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
  Timings t;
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
  Timings t;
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
    Quaternion best;
    double best_overlap = 1e300;
    for (int k = 0; k < kOrientationTries && best_overlap > 0.0; ++k) {
      const Quaternion q = random_orientation(rng);
      const dem::Spheroid si{c, q, a, b};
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

// ---------------------------------------------------------------- scaling at equal conditions

// scaling/{sphere,spheroid}/N: the lattice columns above (height ≈ 2 × diameter at every N, so
// the same aspect), shrunk affinely about their centre by kScalingStrain[shape] (every lattice
// contact loaded alike at every N: the same strain, no compression wave to wait for), walls
// touching the shrunk column, kScalingSettle steps of compression at kLatticeRate (not timed),
// then kScalingSteps timed steps at the same rate, each iteration from the settled state. Cost
// is thread CPU time (CLOCK_THREAD_CPUTIME_ID) per grain-step, per contact evaluation (pairs
// past the bounding spheres, GeometryCounters3D::evaluations) and per listed neighbour pair;
// the phase split uses the engine's own timers as fractions.
constexpr std::uint64_t kScalingSettle = 100;
constexpr std::uint64_t kScalingSteps = 200;
constexpr double kScalingStrain[2] = {0.005, 0.02};  // spheres, spheroids
constexpr double kScalingContacts[2] = {3.0, 0.3};   // per grain, before timing
constexpr int kScalingMaxChunks = 40;
constexpr double kScalingGrainSteps = 4e6;  // per benchmark run, at least one iteration

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct ScalingSample {
  std::vector<double> ns_per_grain_step;
  double evaluations_per_grain_step = 0.0, pairs_per_grain = 0.0, contacts_per_grain = 0.0;
  double bytes_per_grain = 0.0, rebuilds_per_1000_steps = 0.0, max_overlap = 0.0;
  double neighbour = 0.0, contact = 0.0, integrate = 0.0;  // fractions of the engine's total
};
std::map<std::pair<std::string, std::size_t>, ScalingSample>& scaling_samples() {
  static std::map<std::pair<std::string, std::size_t>, ScalingSample> m;
  return m;
}

// The grains of the column, shrunk by `strain` about the centre; walls touching them.
template <class Engine>
std::unique_ptr<Engine> scaling_column(std::size_t n, bool spheroids) {
  Particles3D g;
  if (spheroids) {
    g = spheroid_lattice(n, kAlphaThesis).grains;
  } else {
    // The sites of column() above, without its pre-compression.
    g.resize(n);
    Random rng(1);
    const double d = 2.0 * kR;
    double radius = std::cbrt(n * d * d * d / (4.0 * std::numbers::pi * std::sqrt(2.0)));
    std::vector<Vec3> sites;
    for (;; radius *= 1.01) {
      sites = hcp_sites(d, radius, 0.0, 4.0 * radius);
      if (sites.size() >= n) break;
    }
    for (std::size_t i = 0; i < n; ++i) {
      g.set_position(i, sites[i]);
      g.set_orientation(i, random_orientation(rng));
      g.a[i] = g.b[i] = kR;
    }
  }
  const double s = 1.0 - kScalingStrain[spheroids ? 1 : 0];
  double zlo = 1e300, zhi = -1e300;
  for (std::size_t i = 0; i < n; ++i) zlo = std::min(zlo, g.z[i]), zhi = std::max(zhi, g.z[i]);
  const double zc = 0.5 * (zlo + zhi);
  double lower = 1e300, upper = -1e300, radius = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] *= s;
    g.y[i] *= s;
    g.z[i] = zc + s * (g.z[i] - zc);
    const dem::Spheroid sp = SpheroidKernel::spheroid(g, i);
    const double hz = dem::support(sp, {0, 0, 1});
    lower = std::min(lower, sp.centre.z - hz);
    upper = std::max(upper, sp.centre.z + hz);
    const double rho = std::hypot(sp.centre.x, sp.centre.y);
    const Vec3 radial = rho > 0 ? Vec3{sp.centre.x / rho, sp.centre.y / rho, 0} : Vec3{1, 0, 0};
    radius = std::max(radius, rho + dem::support(sp, radial));
  }
  auto e = std::make_unique<Engine>(params());
  e->set_dies(lower, upper);
  e->set_profile({{radius, lower - 4 * kR}, {radius, upper + 4 * kR}});
  e->place(g);
  // Compress (not timed) in chunks of kScalingSettle steps until the contacts per grain reach
  // the shape's target: small columns, mostly surface, unload quickly after the shrink.
  const double span = static_cast<double>(kScalingSettle) * e->time_step();
  const double target = kScalingContacts[spheroids ? 1 : 0];
  for (int k = 0; k < kScalingMaxChunks; ++k) {
    const double lo = e->dies().lower(), hi = e->dies().upper();
    e->advance_dies(lo, hi - kLatticeRate * (hi - lo) * span, span);
    const double c = static_cast<double>(e->measure().contacts) / static_cast<double>(n);
    if (c >= target) break;
  }
  return e;
}

template <class Engine>
void scaling_benchmark(benchmark::State& state, std::string shape, std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Engine>> cache;
  auto& e = cache[n];
  if (!e) e = scaling_column<Engine>(n, shape == "spheroid");
  const typename Engine::State start = e->save();
  const double span = static_cast<double>(kScalingSteps) * e->time_step();
  const double pairs0 = static_cast<double>(e->neighbours().pairs().size());
  std::uint64_t grain_steps = 0, evaluations = 0, rebuilds = 0, steps = 0;
  double cpu = 0.0, pair_steps = 0.0, max_overlap = 0.0;
  Timings t;
  for (auto _ : state) {
    e->restore(start);
    const std::uint64_t b0 = e->neighbours().builds();
    const double lower = e->dies().lower(), upper = e->dies().upper();
    const double c0 = thread_cpu_seconds();
    const IncrementStats3D s =
        e->advance_dies(lower, upper - kLatticeRate * (upper - lower) * span, span);
    const double c1 = thread_cpu_seconds();
    state.SetIterationTime(c1 - c0);
    cpu += c1 - c0;
    steps += s.steps;
    grain_steps += s.steps * n;
    evaluations += s.geometry.evaluations;
    rebuilds += e->neighbours().builds() - b0;
    // The list only changes at a rebuild: the mean of its length at both ends of the window.
    pair_steps += 0.5 * (pairs0 + static_cast<double>(e->neighbours().pairs().size())) *
                  static_cast<double>(s.steps);
    max_overlap = std::max(max_overlap, s.max_overlap);
    t.neighbour += s.timings.neighbour;
    t.contact += s.timings.contact;
    t.integrate += s.timings.integrate + s.timings.liquid;
    t.total += s.timings.total;
  }
  const double gs = static_cast<double>(grain_steps);
  ScalingSample& m = scaling_samples()[{shape, n}];
  m.ns_per_grain_step.push_back(1e9 * cpu / gs);
  m.evaluations_per_grain_step = static_cast<double>(evaluations) / gs;
  m.pairs_per_grain = pair_steps / gs;
  m.rebuilds_per_1000_steps = 1e3 * static_cast<double>(rebuilds) / static_cast<double>(steps);
  m.max_overlap = max_overlap;
  m.neighbour = t.neighbour / t.total;
  m.contact = t.contact / t.total;
  m.integrate = t.integrate / t.total;
  e->restore(start);
  m.contacts_per_grain = static_cast<double>(e->measure().contacts) / static_cast<double>(n);
  m.bytes_per_grain = static_cast<double>(e->memory_bytes()) / static_cast<double>(n);
  state.counters["ns/grain_step"] = 1e9 * cpu / gs;
  state.counters["ns/eval"] = evaluations ? 1e9 * cpu / static_cast<double>(evaluations) : 0.0;
  state.counters["ns/pair"] = 1e9 * cpu / pair_steps;
  state.counters["contacts/grain"] = m.contacts_per_grain;
  state.counters["rebuilds/1000"] = m.rebuilds_per_1000_steps;
}

void register_scaling() {
  for (const std::size_t n : kSizes) {
    const std::string tag = "/" + std::to_string(n);
    const auto iterations = static_cast<benchmark::IterationCount>(
        std::max(1.0, std::round(kScalingGrainSteps / static_cast<double>(kScalingSteps * n))));
    benchmark::RegisterBenchmark(("scaling/sphere" + tag).c_str(), scaling_benchmark<SphereEngine>,
                                 "sphere", n)
        ->Iterations(iterations)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("scaling/spheroid" + tag).c_str(),
                                 scaling_benchmark<SpheroidEngine>, "spheroid", n)
        ->Iterations(iterations)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
}

void print_scaling_summary() {
  auto& m = scaling_samples();
  if (m.empty()) return;
  std::printf(
      "\nScaling at equal conditions: lattice columns of height 2 x diameter shrunk by %.1f %% "
      "(spheres) / %.1f %% (spheroids), %llu settling steps, %llu timed steps at %.0f/s; thread "
      "CPU time, medians over repetitions, ratios to N = 1e3:\n",
      100 * kScalingStrain[0], 100 * kScalingStrain[1],
      static_cast<unsigned long long>(kScalingSettle),
      static_cast<unsigned long long>(kScalingSteps), kLatticeRate);
  std::printf("%-9s %7s %9s %7s %8s %8s %9s %8s %8s %7s %8s %8s %14s\n", "shape", "N", "ns/gstep",
              "vs 1e3", "ns/eval", "ns/pair", "contacts", "evals", "pairs", "B/grain", "vs 1e3",
              "rebuild", "nbr/cnt/intg");
  std::printf("%-9s %7s %9s %7s %8s %8s %9s %8s %8s %7s %8s %8s %14s\n", "", "", "", "", "", "",
              "/grain", "/gstep", "/grain", "", "", "/1e3 st", "%");
  for (const char* shape : {"sphere", "spheroid"})
    for (const std::size_t n : kSizes) {
      const auto it = m.find({shape, n});
      if (it == m.end()) continue;
      const ScalingSample& s = it->second;
      const auto base = m.find({shape, kSizes[0]});
      const double ns = median(s.ns_per_grain_step);
      const double ns0 = base != m.end() ? median(base->second.ns_per_grain_step) : 0.0;
      const double b0 = base != m.end() ? base->second.bytes_per_grain : 0.0;
      std::printf(
          "%-9s %7zu %9.1f %7.2f %8.1f %8.1f %9.2f %8.2f %8.2f %7.0f %8.2f %8.1f "
          "%4.0f/%2.0f/%2.0f\n",
          shape, n, ns, ns0 > 0 ? ns / ns0 : 0.0, ns / s.evaluations_per_grain_step,
          ns / s.pairs_per_grain, s.contacts_per_grain, s.evaluations_per_grain_step,
          s.pairs_per_grain, s.bytes_per_grain, b0 > 0 ? s.bytes_per_grain / b0 : 0.0,
          s.rebuilds_per_1000_steps, 100 * s.neighbour, 100 * s.contact, 100 * s.integrate);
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
  mushy::dem3d::register_scaling();
  mushy::bench::RatioReporter reporter("ns/grain_step", mushy::dem3d::baseline, 1.0,
                                       "ns/grain-step", benchmark::ConsoleReporter::OO_Tabular);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  mushy::dem3d::print_lattice_summary();
  mushy::dem3d::print_scaling_summary();
  benchmark::Shutdown();
  return 0;
}
