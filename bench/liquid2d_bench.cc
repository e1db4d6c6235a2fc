// Cost of one LiquidCells2D::update() split into triangulation (move / flip / rebuild and the
// cells' read-out), geometry (cell shapes, degeneracy, free surface) and pressure ([5.1]
// increments, [5.2]/[5.3] exchange, [5.7]/[5.5] loads), for 314 discs (the thesis's 2D billet,
// cases/billet_discs_2d.toml), 10⁴ and 10⁵, keeping the triangulation (the default) against
// rebuilding it every update (LiquidParameters::rebuild_every_step).
//
// The grains: a jittered hexagonal lattice (not a random packing: random sequential addition
// jams near 55 %) at solid fraction 65 % (spacing d = 2.36 r), the n sites nearest the centre in
// the max-norm (a square billet), each coordinate jittered by ±0.12 r (the discs do not overlap:
// the gap is 0.36 r). Every update moves them as a DEM step would: a uniform compression field
// (y shrinks, x grows at the same rate, area kept), the largest displacement `step`, plus
// Gaussian noise of standard deviation `step` per coordinate; `step` is the second argument in
// units of 1e-4 r (10: 1e-3 r, a DEM step; 100: updating the cells every ~10th step).
// Counters: milliseconds per update (wall clock of the class's own timers), the
// triangulation's share of the update, flips and rebuilds per update; the summary at the end
// gives the medians over the interleaved repetitions and keep/rebuild ratios.
//
// The share is of the liquid module's update (triangulation + geometry + pressure, the
// class's own timers), not of the whole DEM step.
//
//   build-h7/bin/liquid2d_bench                              # ~1-2 min
//   build-h7/bin/liquid2d_bench --benchmark_filter=/10000/   # one size
//
// Measured (medians of 5 interleaved repetitions, machine shared with a CI build, load ~2.5 on
// 2 cores); "before" is liquid_cells_2d.cc at commit 45888d0 (every point moved through CGAL's
// handles, orientation and in-circle tests by following CGAL's face pointers, cells read out
// in two passes), "after" this version (the tests on flat arrays in CGAL's storage order, only
// the cells at changed vertices read again, relocation by removal + insertion; see
// liquid_cells_2d.h); the two binaries run back to back (/tmp copy of the old build, then
// this one), so before / after ratios are noisier than the keep / rebuild ratios:
//   (ms per update: tri / geom / press, tri share; rebuild: tri, share; keep/rebuild ratios of
//   the triangulation and of the whole update)
//                 keep                                rebuild          keep / rebuild
//   n       step  tri     geom   press  share        tri     share    tri    total
//   before
//   314     1e-3  0.0137  0.128  0.053  0.072        0.072   0.245    0.19   0.65
//   314     1e-2  0.0179  0.136  0.056  0.086        0.121   0.320    0.15   0.57
//   10⁴     1e-3  1.53    5.08   2.98   0.169        6.11    0.348    0.25   0.55
//   10⁴     1e-2  1.48    4.37   2.39   0.180        5.96    0.349    0.25   0.48
//   10⁵     1e-3  23.2    46.1   32.7   0.228        63.8    0.324    0.36   0.52
//   10⁵     1e-2  29.1    55.0   36.7   0.232        75.0    0.298    0.39   0.48
//   after
//   314     1e-3  0.0097  0.144  0.053  0.052        0.075   0.268    0.13   0.74
//   314     1e-2  0.0245  0.152  0.073  0.091        0.138   0.335    0.18   0.60
//   10⁴     1e-3  1.35    4.89   3.04   0.137        6.60    0.401    0.21   0.56
//   10⁴     1e-2  1.51    4.84   3.01   0.162        6.52    0.370    0.23   0.52
//   10⁵     1e-3  17.3    53.0   34.4   0.166        80.4    0.366    0.22   0.52
//   10⁵     1e-2  22.8    65.1   40.3   0.175        80.7    0.315    0.28   0.49
// (An earlier after-run at higher load: 10⁵ 1e-3 tri 14.0 ms, share 0.163; 1e-2 14.8, 0.167.)
// Where the kept update's triangulation time goes at 10⁵, 1e-3 (std::chrono around the phases,
// one run): the fused orientation + in-circle pass ~6 ms, re-reading every cell ~7-8 ms in
// the ~2/3 of updates where a hull flip changed the number of finite faces (the cells after
// it renumber), gathering the centres 0.5 ms, writing CGAL's points, hull, Lawson and
// relocations < 0.5 ms. Before: following CGAL's neighbour pointers in the Lawson edge pass
// (cache misses on ~11 MB of faces) was a third of move_in_place, and most updates have a
// cell inverted at the billet's edge (thin hull cells), whose send-back pass went over every
// cell again; the read-out was two passes over CGAL's faces every update. (CGAL's own move,
// used for the relocation before, inserts before it removes, which would renumber the cells
// after the faces it frees: hence removal + insertion now.)
// The whole 2D billet (314 discs, `mushy run cases/billet_discs_2d.toml`, 3 % in 3 increments):
// triangulation 0.11 s of 1.66 s DEM time per increment (6.6 %), liquid module 1.53 s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench/ratio_reporter.h"
#include "dem_service/liquid/cells/liquid_cells_2d.h"

namespace mushy::dem::liquid {
namespace {

constexpr double kRadius = 1.28e-4;  // m: 314 discs at 65 % in a 5 mm square
constexpr double kFraction = 0.65;

struct Packing {
  std::vector<Vec2> x, v;
  std::vector<double> r;
};

Packing square_billet(int n, unsigned seed) {
  // Hexagonal cell area (√3/2) d² holds one disc: π r² / ((√3/2) d²) = fraction.
  const double d = kRadius * std::sqrt(2.0 * std::numbers::pi / (std::sqrt(3.0) * kFraction));
  const double h = d * std::sqrt(3.0) / 2.0;
  const double half = 0.5 * std::sqrt(n * d * h);  // half-side of the square holding n sites
  const int mx = static_cast<int>(std::ceil(1.3 * half / d)) + 2;
  const int my = static_cast<int>(std::ceil(1.3 * half / h)) + 2;
  std::vector<std::pair<double, Vec2>> sites;
  for (int j = -my; j <= my; ++j)
    for (int i = -mx; i <= mx; ++i) {
      const Vec2 p{(i + 0.5 * (j & 1)) * d, j * h};
      sites.emplace_back(std::max(std::abs(p.x), std::abs(p.y)), p);
    }
  std::stable_sort(sites.begin(), sites.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.12 * kRadius, 0.12 * kRadius);
  Packing pk;
  for (int g = 0; g < n; ++g) {
    pk.x.push_back(sites[g].second + Vec2{u(rng), u(rng)});
    pk.v.push_back({});
    pk.r.push_back(kRadius);
  }
  return pk;
}

void run(benchmark::State& state, bool rebuild) {
  const int n = static_cast<int>(state.range(0));
  const double step = static_cast<double>(state.range(1)) * 1e-4 * kRadius;
  Packing pk = square_billet(n, 7);
  LiquidParameters p;
  p.rebuild_every_step = rebuild;
  p.thickness = 1e-3;
  LiquidCells2D cells(p);
  const double dt = 1e-7;
  cells.update(pk.x, pk.r, pk.v, dt);
  double extent = 0.0;
  for (const Vec2& x : pk.x) extent = std::max({extent, std::abs(x.x), std::abs(x.y)});
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  double tri = 0, geo = 0, pre = 0, flips = 0, rebuilds = 0;
  for (auto _ : state) {
    for (std::size_t g = 0; g < pk.x.size(); ++g) {
      Vec2& x = pk.x[g];
      const Vec2 v = Vec2{x.x, -x.y} * (step / extent) + Vec2{noise(rng), noise(rng)} * step;
      x += v;
      pk.v[g] = v / dt;
    }
    cells.update(pk.x, pk.r, pk.v, dt);
    const auto& s = cells.stats();
    tri += s.triangulation_seconds;
    geo += s.geometry_seconds;
    pre += s.pressure_seconds;
    flips += static_cast<double>(s.flips);
    rebuilds += s.rebuilt;
  }
  const double k = static_cast<double>(state.iterations());
  state.counters["tri_ms"] = 1e3 * tri / k;
  state.counters["geom_ms"] = 1e3 * geo / k;
  state.counters["press_ms"] = 1e3 * pre / k;
  state.counters["total_ms"] = 1e3 * (tri + geo + pre) / k;
  state.counters["tri_share"] = tri / (tri + geo + pre);
  state.counters["flips"] = flips / k;
  state.counters["rebuilt"] = rebuilds / k;
  state.counters["cells"] = static_cast<double>(cells.cells().size());
}

void BM_keep(benchmark::State& s) {
  run(s, false);
}
void BM_rebuild(benchmark::State& s) {
  run(s, true);
}

void sized(benchmark::internal::Benchmark* b) {
  for (int n : {314, 10000, 100000})
    for (int step : {10, 100}) b->Args({n, step});
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_keep)->Apply(sized);
BENCHMARK(BM_rebuild)->Apply(sized);

// Keeps the median aggregates' counters and prints, per size and step, the split of both
// variants and the keep / rebuild ratios.
class SplitReporter : public benchmark::ConsoleReporter {
 public:
  SplitReporter() { output_options_ = OO_Tabular; }
  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred || r.run_type != Run::RT_Aggregate || r.aggregate_name != "median")
        continue;
      auto& c = medians_[r.run_name.args][r.run_name.function_name];
      for (const auto& [name, counter] : r.counters) c[name] = counter.value;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf(
        "\nSummary (medians, ms per update):\n%-12s %-8s %8s %8s %8s %8s %6s | %-8s %8s %8s "
        "%6s | %9s %9s\n",
        "n/step", "keep:", "tri", "geom", "press", "total", "share", "rebuild:", "tri", "total",
        "share", "tri k/r", "total k/r");
    for (const auto& [args, runs] : medians_) {
      const auto k = runs.find("BM_keep"), r = runs.find("BM_rebuild");
      if (k == runs.end() || r == runs.end()) continue;
      auto get = [](const auto& it, const char* name) { return it->second.at(name); };
      std::printf(
          "%-12s %-8s %8.4g %8.4g %8.4g %8.4g %6.3f | %-8s %8.4g %8.4g %6.3f | %9.3f %9.3f\n",
          args.c_str(), "", get(k, "tri_ms"), get(k, "geom_ms"), get(k, "press_ms"),
          get(k, "total_ms"), get(k, "tri_share"), "", get(r, "tri_ms"), get(r, "total_ms"),
          get(r, "tri_share"), get(k, "tri_ms") / get(r, "tri_ms"),
          get(k, "total_ms") / get(r, "total_ms"));
    }
    std::fflush(stdout);
  }

 private:
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> medians_;
};

}  // namespace
}  // namespace mushy::dem::liquid

int main(int argc, char** argv) {
  std::vector<std::string> defaults{
      "--benchmark_repetitions=5", "--benchmark_enable_random_interleaving=true",
      "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.3"};
  std::vector<char*> args = mushy::bench::with_default_flags(argc, argv, defaults);
  int n = static_cast<int>(args.size()) - 1;
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  mushy::dem::liquid::SplitReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
