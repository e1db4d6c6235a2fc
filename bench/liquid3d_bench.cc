// Cost of one LiquidCells3D::update() split into triangulation (maintenance + read-out),
// geometry (cell shapes, degeneracy, free surface), pressure ([6.1] increments, exchange, bulk
// term) and loads ([6.7], [6.5]), for 357 spheres (the thesis's 3D billet), 10⁴ and 10⁵, and
// four ways of keeping the tetrahedralisation:
//   verify   every predicate checked exactly, flips, relocations (TopologyUpdate3D::kVerify,
//            the default),
//   update   margins + exact checks past them + relocation (kMargins),
//   exact    kMargins without margins: every star checked exactly each update,
//   rebuild  rebuilt from scratch every update (the thesis).
// The grains: a jittered FCC packing (nearest-neighbour spacing s = 0.1 mm, radius 0.45 s,
// solid fraction ≈ 0.54, jitter ±0.05 s) in a cylinder of height = diameter, upset at a
// nominal strain rate with random fluctuations; the step's displacement relative to s is the
// second argument in units of 1e-6 (1: a DEM step at dt ≈ 1e-7 s; 1000: updating the cells
// only every ~1000th step). Counters are milliseconds per update (CPU of this thread) and the
// triangulation's share of the update; also grains past their margin and relocated per update.
//
//   build-liquid3d/bin/liquid3d_bench
//   build-liquid3d/bin/liquid3d_bench --benchmark_filter=update/357
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "dem_service/liquid/cells/liquid_cells_3d.h"

namespace mushy::dem::liquid {
namespace {

constexpr double kSpacing = 1e-4;  // m

struct Packing {
  std::vector<Vec3> x, v;
  std::vector<double> r;
};

// The n FCC sites nearest the axis-centre of a cylinder of height = diameter, jittered.
Packing cylinder_packing(int n, unsigned seed) {
  const double a = kSpacing * std::sqrt(2.0);  // cubic cell of FCC
  // 4 sites per a³: a cylinder of radius R and height 2R holds n of them at R³ = n a³ / (8π).
  const double radius = std::cbrt(n * a * a * a / (8.0 * std::numbers::pi));
  // Candidates in a box a bit larger than the cylinder, sorted by the cylinder "norm".
  std::vector<std::pair<double, Vec3>> sites;
  const int m = static_cast<int>(std::ceil(1.3 * radius / a)) + 1;
  const Vec3 basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = -m; k <= m; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i)
        for (const Vec3& b : basis) {
          const Vec3 p = (Vec3(i, j, k) + b) * a;
          const double key = std::max(std::hypot(p.x, p.y), std::abs(p.z));
          sites.emplace_back(key, p);
        }
  std::sort(sites.begin(), sites.end(),
            [](const auto& l, const auto& r) { return l.first < r.first; });
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.05 * kSpacing, 0.05 * kSpacing);
  Packing pk;
  for (int g = 0; g < n; ++g) {
    pk.x.push_back(sites[g].second + Vec3{u(rng), u(rng), u(rng)});
    pk.v.push_back({});
    pk.r.push_back(0.45 * kSpacing);
  }
  return pk;
}

void run(benchmark::State& state, int mode) {
  const int n = static_cast<int>(state.range(0));
  const double step = static_cast<double>(state.range(1)) * 1e-6 * kSpacing;
  Packing pk = cylinder_packing(n, 7);
  LiquidParameters p;
  p.rebuild_every_step = mode == 2;
  LiquidCells3DOptions o;
  o.topology = mode == 3 ? TopologyUpdate3D::kVerify : TopologyUpdate3D::kMargins;
  o.use_margins = mode != 1;
  LiquidCells3D cells(p, o);
  const double dt = 1e-7;
  cells.update(pk.x, pk.r, pk.v, dt);
  double height = 0.0;
  for (const Vec3& x : pk.x) height = std::max(height, std::abs(x.z));
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  double tri = 0, geo = 0, pre = 0, loads = 0, past = 0, reloc = 0, rebuilds = 0;
  for (auto _ : state) {
    // Upsetting: z shrinks, x and y grow at half the rate (volume kept), the largest
    // displacement about `step`; plus fluctuations of step / 2.
    for (std::size_t g = 0; g < pk.x.size(); ++g) {
      Vec3& x = pk.x[g];
      const Vec3 v = Vec3{0.5 * x.x, 0.5 * x.y, -x.z} * (step / height) +
                     Vec3{noise(rng), noise(rng), noise(rng)} * (0.5 * step);
      x += v;
      pk.v[g] = v / dt;
    }
    cells.update(pk.x, pk.r, pk.v, dt);
    const auto& s = cells.stats();
    const auto& m = cells.motion_stats();
    tri += s.triangulation_seconds;
    geo += s.geometry_seconds;
    pre += s.pressure_seconds - m.loads_seconds;
    loads += m.loads_seconds;
    past += m.past_margin;
    reloc += m.relocated;
    rebuilds += s.rebuilt;
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["tri_ms"] = 1e3 * tri / k;
  state.counters["geom_ms"] = 1e3 * geo / k;
  state.counters["press_ms"] = 1e3 * pre / k;
  state.counters["loads_ms"] = 1e3 * loads / k;
  state.counters["tri_share"] = tri / (tri + geo + pre + loads);
  state.counters["past_margin"] = past / k;
  state.counters["relocated"] = reloc / k;
  state.counters["rebuilt"] = rebuilds / k;
  state.counters["cells"] = static_cast<double>(cells.cells().size());
}

void BM_update(benchmark::State& s) {
  run(s, 0);
}
void BM_exact(benchmark::State& s) {
  run(s, 1);
}
void BM_rebuild(benchmark::State& s) {
  run(s, 2);
}
void BM_verify(benchmark::State& s) {
  run(s, 3);
}

void sized(benchmark::internal::Benchmark* b) {
  for (int n : {357, 10000, 100000})
    for (int step : {1, 1000}) b->Args({n, step});
  b->Unit(benchmark::kMillisecond);
  b->MinTime(0.5);
}

BENCHMARK(BM_verify)->Apply(sized);
BENCHMARK(BM_update)->Apply(sized);
BENCHMARK(BM_exact)->Apply(sized);
BENCHMARK(BM_rebuild)->Apply(sized);

}  // namespace
}  // namespace mushy::dem::liquid

BENCHMARK_MAIN();
