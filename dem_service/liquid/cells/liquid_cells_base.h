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

  // Forgets the cells and the pressure history (Derived clears its triangulation).
  void reset_state() {
    mesh.clear();
    model.reset();
    stats = TopologyStats{};
    totals = LiquidTotals{};
  }
};

}  // namespace mushy::dem::liquid
