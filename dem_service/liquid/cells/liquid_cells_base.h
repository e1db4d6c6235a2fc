#pragma once
// What LiquidCells2D and LiquidCells3D share around their Delaunay triangulations (which are
// dimension-specific and stay in their .cc files with CGAL): the input checks, the state (mesh,
// pressure model, loads, totals, stats) and one update's sequence with its counting and timing:
// rebuild or keep the triangulation, read the cells out, their shapes and classification, the
// pressure model [5.1]–[5.3]/[6.1]–[6.3], the loads [5.5], [5.7]/[6.5], [6.7].
//
// Derived (CRTP: the pimpl of the 2D or 3D class) has `handle`, one vertex per grain (empty
// before the first update), kWho (the prefix of its error messages) and the triangulation:
//   const char* keep_triangulation(centres)  the kept triangulation carried to the new centres;
//                                            nullptr, or why it must be rebuilt
//   void build_triangulation(centres)        from scratch; throws std::invalid_argument
//   void read_cells_out(bool rebuilt)        mesh.vertices, neighbours, previous
//   void cell_shapes(centres, radii)         mesh.shape
// and may replace the hooks begin_update(), end_topology() (its counts into stats) and
// note_loads_seconds(). Header-only and free of CGAL: only the two .cc files include it.
#include <chrono>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "dem_service/liquid/cells/cell_pressure.h"
#include "dem_service/liquid/cells/liquid_parameters.h"
#include "dem_service/liquid/cells/topology_stats.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem::liquid {

template <class Derived, class Vec, int N>
struct LiquidCellsBase {
  using Clock = std::chrono::steady_clock;

  LiquidParameters p;
  CellMesh<Vec, N> mesh;
  GrainLoads<Vec> grain_loads;
  LiquidTotals totals;
  TopologyStats stats;
  CellPressureModel<Vec, N> model;
  std::string rebuild_reason_text;  // stats.rebuild_reason after a checkpoint was read

  static double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  }

  static bool finite(const Vec& v) {
    if constexpr (requires { v.z; }) {
      return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    } else {
      return std::isfinite(v.x) && std::isfinite(v.y);
    }
  }

  // One entry per grain, at least N grains (a cell's vertices), finite centres and velocities,
  // radii and dt finite and > 0; else std::invalid_argument.
  static void check_inputs(std::span<const Vec> centres, std::span<const double> radii,
                           std::span<const Vec> velocities, double dt) {
    const std::string who = Derived::kWho;
    const std::size_t n = centres.size();
    if (radii.size() != n || velocities.size() != n)
      throw std::invalid_argument(who +
                                  ": centres, radii and velocities must have one entry per grain "
                                  "(got " +
                                  std::to_string(n) + ", " + std::to_string(radii.size()) + ", " +
                                  std::to_string(velocities.size()) + ")");
    if (n < static_cast<std::size_t>(N))
      throw std::invalid_argument(who + ": need at least " + std::to_string(N) + " grains, got " +
                                  std::to_string(n));
    if (!(dt > 0.0) || !std::isfinite(dt))
      throw std::invalid_argument(who + ": dt must be finite and > 0, got " + std::to_string(dt));
    for (std::size_t g = 0; g < n; ++g) {
      if (!finite(centres[g]) || !finite(velocities[g]))
        throw std::invalid_argument(who + ": grain " + std::to_string(g) +
                                    " has a non-finite centre or velocity");
      if (!(radii[g] > 0.0) || !std::isfinite(radii[g]))
        throw std::invalid_argument(who + ": grain " + std::to_string(g) + " has radius " +
                                    std::to_string(radii[g]) + "; radii must be finite and > 0");
    }
  }

  [[noreturn]] static void throw_same_centre(int g, int other) {
    throw std::invalid_argument(std::string(Derived::kWho) + ": grain " + std::to_string(g) +
                                " has the same centre as grain " + std::to_string(other));
  }

  // After a fresh triangulation of n grains: handle[g] = grain g's vertex (vertices with a
  // negative grain are not grains). Throws if a grain has none (its centre is another's).
  template <class Triangulation>
  void index_grains(const Triangulation& dt, std::size_t n) {
    auto& handle = static_cast<Derived&>(*this).handle;
    using Handle = typename std::remove_reference_t<decltype(handle)>::value_type;
    handle.assign(n, Handle());
    for (auto v : dt.finite_vertex_handles())
      if (v->info().grain >= 0) handle[v->info().grain] = v;
    for (std::size_t g = 0; g < n; ++g)
      if (handle[g] == Handle())
        throw std::invalid_argument(std::string(Derived::kWho) + ": grain " + std::to_string(g) +
                                    " has the same centre as another grain");
  }

  // The hooks Derived may replace.
  void begin_update() {}
  void end_topology() {}
  void note_loads_seconds(double) {}

  void update(std::span<const Vec> centres, std::span<const double> radii,
              std::span<const Vec> velocities, double dt) {
    Derived& d = static_cast<Derived&>(*this);
    TopologyStats& s = stats;
    auto t0 = Clock::now();
    s.flips = 0;
    s.relocated = 0;
    s.rebuild_reason = nullptr;
    d.begin_update();
    if (d.handle.empty()) {
      s.rebuild_reason = "first update";
    } else if (d.handle.size() != centres.size()) {
      s.rebuild_reason = "the number of grains changed";
    } else if (p.rebuild_every_step) {
      s.rebuild_reason = "rebuild_every_step";
    } else {
      s.rebuild_reason = d.keep_triangulation(centres);
    }
    s.rebuilt = s.rebuild_reason != nullptr;
    if (s.rebuilt) {
      d.build_triangulation(centres);
      ++s.rebuilds;
    } else {
      s.rebuild_reason = "";
      ++s.moves;
    }
    d.end_topology();
    s.flips_total += s.flips;
    s.relocated_total += s.relocated;
    d.read_cells_out(s.rebuilt);
    s.triangulation_seconds = seconds_since(t0);

    t0 = Clock::now();
    d.cell_shapes(centres, radii);
    classify(radii);
    s.geometry_seconds = seconds_since(t0);

    t0 = Clock::now();
    model.advance(mesh, centres, radii, velocities, dt, p, s.rebuilt, totals,
                  &s.reynolds_guard_hits);
    const auto t1 = Clock::now();
    CellPressureModel<Vec, N>::loads(mesh, radii, velocities, p, grain_loads,
                                     &s.reynolds_guard_hits);
    d.note_loads_seconds(seconds_since(t1));
    s.pressure_seconds = seconds_since(t0);

    ++s.updates;
    s.triangulation_seconds_total += s.triangulation_seconds;
    s.geometry_seconds_total += s.geometry_seconds;
    s.pressure_seconds_total += s.pressure_seconds;
  }

  // Degenerate / alpha removal and the free surface, with the alpha radius from the mean grain
  // radius.
  void classify(std::span<const double> radii) {
    double mean_radius = 0.0;
    for (double r : radii) mean_radius += r;
    mean_radius /= static_cast<double>(radii.size());
    CellPressureModel<Vec, N>::classify(mesh, p, p.alpha_radius_factor * mean_radius, totals);
  }

  // The checkpoint of what is shared: the cells of the last update (the next one carries them
  // over), the loads and totals read after it, the counters and the pressure model's history.
  // Derived writes its triangulation before this. read_common() into a fresh object only.
  static void put_vecs(StateWriter& w, const std::vector<Vec>& v) {
    std::vector<double> flat;
    flat.reserve(v.size() * N);
    for (const Vec& x : v) append(flat, x);
    w.put_doubles(flat);
  }
  static std::vector<Vec> get_vecs(StateReader& r, const char* what, std::size_t n) {
    const std::vector<double> flat = r.get_doubles(what, n * kDim);
    std::vector<Vec> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = vec_at(flat, i * kDim);
    return v;
  }
  static constexpr std::size_t kDim = N - 1;
  static void append(std::vector<double>& out, const Vec& x) {
    out.push_back(x.x);
    out.push_back(x.y);
    if constexpr (kDim == 3) out.push_back(x.z);
  }
  static Vec vec_at(const std::vector<double>& flat, std::size_t i) {
    Vec x{};
    x.x = flat[i];
    x.y = flat[i + 1];
    if constexpr (kDim == 3) x.z = flat[i + 2];
    return x;
  }
  template <class A>
  static std::vector<int> flat_ints(const std::vector<A>& v) {
    std::vector<int> out;
    out.reserve(v.size() * N);
    for (const auto& a : v) out.insert(out.end(), a.begin(), a.end());
    return out;
  }
  static std::vector<std::array<int, N>> arrays_of(const std::vector<int>& flat) {
    std::vector<std::array<int, N>> out(flat.size() / N);
    for (std::size_t c = 0; c < out.size(); ++c)
      for (int j = 0; j < N; ++j) out[c][j] = flat[c * N + j];
    return out;
  }

  void write_common(StateWriter& w) const {
    const std::size_t n = mesh.size();
    w.put_u64(n);
    w.put_ints(flat_ints(mesh.vertices));
    w.put_ints(flat_ints(mesh.neighbours));
    w.put_ints(mesh.previous);
    std::vector<double> sizes, centroids, open, unit_force;
    std::vector<int> degenerate, status;
    for (const auto& sh : mesh.shape) {
      sizes.insert(sizes.end(), {sh.size, sh.liquid, sh.circumradius});
      append(centroids, sh.centroid);
      degenerate.push_back(sh.degenerate ? 1 : 0);
      open.insert(open.end(), sh.open.begin(), sh.open.end());
      for (const Vec& f : sh.unit_force) append(unit_force, f);
    }
    for (const CellStatus st : mesh.status) status.push_back(static_cast<int>(st));
    w.put_u64(mesh.shape.size());
    w.put_doubles(sizes);
    w.put_doubles(centroids);
    w.put_ints(degenerate);
    w.put_doubles(open);
    w.put_doubles(unit_force);
    w.put_ints(status);
    w.put_doubles(mesh.pressure);
    w.put_doubles(mesh.solid_fraction);
    w.put_doubles(mesh.volume_strain);
    w.put_u64(grain_loads.pressure_force.size());
    put_vecs(w, grain_loads.pressure_force);
    put_vecs(w, grain_loads.drag_force);
    const LiquidTotals& t = totals;
    for (const std::size_t k : {t.cells, t.interior, t.free_surface, t.holes, t.exterior,
                                t.new_reference_cells, t.cavitated})
      w.put_u64(k);
    for (const double x : {t.liquid_volume, t.billet_volume, t.reference_volume, t.liquid_volume0,
                           t.global_pressure})
      w.put_f64(x);
    const TopologyStats& s = stats;
    w.put_bool(s.rebuilt);
    w.put_string(s.rebuild_reason ? s.rebuild_reason : "");
    for (const std::uint64_t k : {s.flips, s.relocated, s.updates, s.rebuilds, s.moves,
                                  s.flips_total, s.relocated_total, s.reynolds_guard_hits})
      w.put_u64(k);
    for (const double x :
         {s.triangulation_seconds, s.geometry_seconds, s.pressure_seconds,
          s.triangulation_seconds_total, s.geometry_seconds_total, s.pressure_seconds_total})
      w.put_f64(x);
    model.write(w);
  }

  void read_common(StateReader& r) {
    const std::size_t n = r.get_u64("cells.count");
    mesh.vertices = arrays_of(r.get_ints("cells.vertices", n * N));
    mesh.neighbours = arrays_of(r.get_ints("cells.neighbours", n * N));
    mesh.previous = r.get_ints("cells.previous", n);
    const std::size_t shapes = r.get_u64("cells.shapes");
    if (shapes != n && shapes != 0) r.fail("cells.shapes: neither one per cell nor none");
    const std::vector<double> sizes = r.get_doubles("cells.sizes", 3 * shapes),
                              centroids = r.get_doubles("cells.centroids", kDim * shapes);
    const std::vector<int> degenerate = r.get_ints("cells.degenerate", shapes);
    const std::vector<double> open = r.get_doubles("cells.open", N * shapes),
                              unit_force = r.get_doubles("cells.unit_force", N * kDim * shapes);
    mesh.shape.assign(shapes, {});
    for (std::size_t c = 0; c < shapes; ++c) {
      auto& sh = mesh.shape[c];
      sh.size = sizes[3 * c];
      sh.liquid = sizes[3 * c + 1];
      sh.circumradius = sizes[3 * c + 2];
      sh.centroid = vec_at(centroids, kDim * c);
      sh.degenerate = degenerate[c] != 0;
      for (int j = 0; j < N; ++j) {
        sh.open[j] = open[N * c + j];
        sh.unit_force[j] = vec_at(unit_force, kDim * (N * c + j));
      }
    }
    const std::vector<int> status = r.get_ints("cells.status");
    mesh.status.clear();
    for (const int st : status) {
      if (st < 0 || st > static_cast<int>(CellStatus::kExterior))
        r.fail("cells.status: no such status");
      mesh.status.push_back(static_cast<CellStatus>(st));
    }
    mesh.pressure = r.get_doubles("cells.pressure");
    mesh.solid_fraction = r.get_doubles("cells.solid_fraction");
    mesh.volume_strain = r.get_doubles("cells.volume_strain");
    const std::size_t grains = r.get_u64("cells.loads");
    grain_loads.pressure_force = get_vecs(r, "cells.pressure_force", grains);
    grain_loads.drag_force = get_vecs(r, "cells.drag_force", grains);
    LiquidTotals& t = totals;
    for (std::size_t* k : {&t.cells, &t.interior, &t.free_surface, &t.holes, &t.exterior,
                           &t.new_reference_cells, &t.cavitated})
      *k = r.get_u64("cells.totals");
    for (double* x : {&t.liquid_volume, &t.billet_volume, &t.reference_volume, &t.liquid_volume0,
                      &t.global_pressure})
      *x = r.get_f64("cells.totals");
    TopologyStats& s = stats;
    s.rebuilt = r.get_bool("cells.rebuilt");
    rebuild_reason_text = r.get_string("cells.rebuild_reason");
    s.rebuild_reason = rebuild_reason_text.c_str();
    for (std::uint64_t* k : {&s.flips, &s.relocated, &s.updates, &s.rebuilds, &s.moves,
                             &s.flips_total, &s.relocated_total, &s.reynolds_guard_hits})
      *k = r.get_u64("cells.stats");
    for (double* x :
         {&s.triangulation_seconds, &s.geometry_seconds, &s.pressure_seconds,
          &s.triangulation_seconds_total, &s.geometry_seconds_total, &s.pressure_seconds_total})
      *x = r.get_f64("cells.stats");
    model.read(r);
  }

  // Forgets the cells and the pressure history (Derived clears its triangulation).
  void reset_state() {
    mesh.clear();
    model.reset();
    stats = TopologyStats{};
    totals = LiquidTotals{};
  }
};

}  // namespace mushy::dem::liquid
