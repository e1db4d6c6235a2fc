// The thesis's chapter-6 billet (357 spheres at 57 %, upset between flat dies to 50 %) with both
// pressure models, thesis [6.1]–[6.3] and volume constancy: the billet's volume against the
// reduction, the number of liquid cells, the grains scattered off the billet, and the time per
// step split into triangulation, pressure and the rest (the triangulation's share); then a
// billet of 10⁴ spheres for a few increments (the cost at scale). A whole run per case, so a
// plain program printing tables (no Google Benchmark loop); wall-clock seconds on a shared
// machine: compare the columns of one run, not runs.
//
//   build-billet3d/bin/billet3d_bench                    both models, 357 spheres, then 10⁴
//   build-billet3d/bin/billet3d_bench --count 357 --models thesis --interval 1 --large 0
// Options: --count N (357), --increments N (10), --interval k (cell update every k steps, 1),
// --models thesis|volume|both, --large N (10⁴; 0 = skip), --large-increments N (2),
// --speed m/s (0.1), --bulk Pa (1e10), --free-bulk 0|1 (bulk term in free-surface cells, 0),
// --global Pa (the billet-wide bulk modulus K_g; the case's 1e13), --topology verify|margins
// (how the kept tetrahedralisation follows the grains; verify), --rebuild-fraction x (0.05),
// --mass x (mass scaling; the case's 1e8).
// Measured (build-h2/bin/billet3d_bench --large 0, Release, 2 shared cores under load: read the
// shares and ratios, not the milliseconds), 357 spheres at 57 %, to 50 % in 10 increments, 3810
// DEM steps, cells every step, K = 10 GPa per cell, K_g = 1e13 Pa billet-wide:
//
//   reduction   M/M0 (grains + liquid)   L/L0 (liquid)     V/V0 (cells' union)   detached
//               thesis | vol. const.     thesis | v.c.     thesis | v.c.
//     0.10      1.174  | 1.008           1.587  | 1.027    1.265  | 1.028         0 | 0
//     0.20      1.413  | 1.006           2.391  | 1.021    1.601  | 1.032         0 | 0
//     0.30      1.624  | 1.012           3.100  | 1.039    1.874  | 1.033         0 | 0
//     0.40      1.747  | 1.008           3.514  | 1.027    2.020  | 1.012         0 | 0
//     0.50      1.767  | 1.004           3.580  | 1.013    2.012  | 0.992         0 | 0
//   largest |M/M0 − 1|: thesis 0.77, volume constancy 0.012 (K_g = 1e12: 0.030, L within 10 %)
//
//   ms per step        triangulation  pressure  rest   share   rebuilds/update  flips, relocations
//   thesis             0.46           2.76      0.03   0.142   0.0003           3.35, 0.25
//   volume constancy   0.45           2.54      0.08   0.146   0                4.63, 0.47
//   before (--topology margins, --global 0, same load):
//   thesis             1.85           3.57      0.05   0.338   0.9995
//   volume constancy   2.02           3.87      0.06   0.340   ~1.0 (V/V0 union 1.34 at 25 %,
//                                                              M/M0 1.19, L/L0 1.63)
// The suction that holds the volume is large: the billet-wide pressure runs at −130 to −390 GPa
// and the die force at ~1e6 N (the thesis model: 1e4 to 8e4 N); see the class comment of
// thesis_billet_3d for why the stresses are this size under the mass scaling.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "dem_service/scenes/billet3d.h"

namespace mushy::dem3d {
namespace {

namespace lq = mushy::dem::liquid;

struct Options {
  std::uint32_t count = 357, increments = 10, interval = 1, large = 10000, large_increments = 2;
  std::string models = "both";
  double speed = 0.1, bulk = 1e10, mass = 0.0;  // mass 0: the case's scaling
  int free_bulk = 0;                            // 1: the free-surface cells feel the bulk term
  double global = -1.0;                         // < 0: the case's global_bulk_modulus
  std::string topology = "verify";
  double rebuild_fraction = -1.0;  // < 0: the default
};

const char* name(lq::PressureModel m) {
  return m == lq::PressureModel::kThesis ? "thesis [6.1-6.3]" : "volume constancy";
}

void print_history(const Billet3D& b) {
  const auto& h = b.history();
  const BilletRecord3D& f = h.front();
  std::printf(
      "  reduction  steps  liquid  free removed   M/M0    L/L0  V/V0 (union)  hull/hull0  "
      "global P (GPa)  mean P (GPa)  detached  die F (N)  updates rebuilds  flips relocated  "
      "tri ms/step  press ms/step  rest ms/step  tri share\n");
  for (const BilletRecord3D& r : h) {
    const double n = r.steps > 0 ? static_cast<double>(r.steps) : 1.0;
    const double share = r.total_seconds > 0.0 ? r.triangulation_seconds / r.total_seconds : 0.0;
    std::printf(
        "  %8.3f %6llu %7zu %5zu %7zu %7.4f %7.4f %13.4f %11.4f %15.3f %13.3f %9zu %10.3g %8llu "
        "%8llu %6llu %9llu %12.4f %14.4f %13.4f %10.3f\n",
        r.reduction, static_cast<unsigned long long>(r.steps), r.liquid_cells, r.free_surface,
        r.removed, r.material_volume / f.material_volume, r.liquid_volume / f.liquid_volume,
        r.billet_volume / f.billet_volume, r.hull_volume / f.hull_volume, r.global_pressure * 1e-9,
        r.mean_pressure * 1e-9, r.detached, r.die_force, static_cast<unsigned long long>(r.updates),
        static_cast<unsigned long long>(r.rebuilds), static_cast<unsigned long long>(r.flips),
        static_cast<unsigned long long>(r.relocated), 1e3 * r.triangulation_seconds / n,
        1e3 * r.pressure_seconds / n, 1e3 * r.rest_seconds / n, share);
  }
}

struct Summary {
  double steps = 0, tri = 0, press = 0, coupling = 0, rest = 0, total = 0;
  std::uint64_t updates = 0, rebuilds = 0, flips = 0, relocated = 0;
};

Summary summarise(const Billet3D& b) {
  Summary s;
  for (std::size_t k = 1; k < b.history().size(); ++k) {
    const BilletRecord3D& r = b.history()[k];
    s.steps += static_cast<double>(r.steps);
    s.tri += r.triangulation_seconds;
    s.press += r.pressure_seconds;
    s.coupling += r.coupling_seconds;
    s.rest += r.rest_seconds;
    s.total += r.total_seconds;
    s.updates += r.updates;
    s.rebuilds += r.rebuilds;
    s.flips += r.flips;
    s.relocated += r.relocated;
  }
  return s;
}

void print_summary(const char* label, const Summary& s) {
  const double n = s.steps > 0 ? s.steps : 1.0;
  const double u = s.updates > 0 ? static_cast<double>(s.updates) : 1.0;
  std::printf(
      "  %s: %.0f steps in %.2f s = %.4f ms/step: triangulation %.4f, pressure %.4f, coupling "
      "%.4f, rest %.4f ms/step; triangulation share %.3f; %llu cell updates, %llu rebuilds "
      "(%.4f per update), %.2f flips and %.2f relocations per update\n",
      label, s.steps, s.total, 1e3 * s.total / n, 1e3 * s.tri / n, 1e3 * s.press / n,
      1e3 * s.coupling / n, 1e3 * s.rest / n, s.total > 0 ? s.tri / s.total : 0.0,
      static_cast<unsigned long long>(s.updates), static_cast<unsigned long long>(s.rebuilds),
      static_cast<double>(s.rebuilds) / u, static_cast<double>(s.flips) / u,
      static_cast<double>(s.relocated) / u);
}

// Both models side by side, per reduction: the billet's volume three ways and the grains
// scattered off it; then the time split of each.
void print_side_by_side(const std::vector<const Billet3D*>& runs) {
  if (runs.size() != 2) return;
  const auto &a = runs[0]->history(), &b = runs[1]->history();
  std::printf(
      "\nside by side (%s | %s):\n  reduction      M/M0 (grains + liquid)    L/L0 (liquid)      "
      "V/V0 (cells' union)      detached\n",
      name(runs[0]->params().liquid.model), name(runs[1]->params().liquid.model));
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    auto ratio = [](const std::vector<BilletRecord3D>& h, std::size_t i, auto member) {
      return h[i].*member / (h.front().*member);
    };
    std::printf(
        "  %8.3f %12.4f | %-9.4f %9.4f | %-9.4f %9.4f | %-9.4f %6zu | %zu\n", a[k].reduction,
        ratio(a, k, &BilletRecord3D::material_volume),
        ratio(b, k, &BilletRecord3D::material_volume), ratio(a, k, &BilletRecord3D::liquid_volume),
        ratio(b, k, &BilletRecord3D::liquid_volume), ratio(a, k, &BilletRecord3D::billet_volume),
        ratio(b, k, &BilletRecord3D::billet_volume), a[k].detached, b[k].detached);
  }
  for (const Billet3D* r : runs) print_summary(name(r->params().liquid.model), summarise(*r));
}

std::unique_ptr<Billet3D> run_case(lq::PressureModel model, const Options& o) {
  Billet3DParams p = thesis_billet_3d(model, o.count, 0.57);
  const double scale = std::cbrt(o.count / 357.0);  // other counts: the grain size kept
  p.radius *= scale;
  p.height *= scale;
  p.increments = o.increments;
  p.update_interval = o.interval;
  p.die_speed = o.speed;
  if (model == lq::PressureModel::kVolumeConstancy) p.liquid.bulk_modulus = o.bulk;
  if (o.mass > 0.0) p.engine.mass_scaling = o.mass;
  p.liquid.bulk_on_free_surface = o.free_bulk != 0;
  if (o.global >= 0.0) p.liquid.global_bulk_modulus = o.global;
  p.cells.topology =
      o.topology == "margins" ? lq::TopologyUpdate3D::kMargins : lq::TopologyUpdate3D::kVerify;
  if (o.rebuild_fraction >= 0.0) p.cells.rebuild_fraction = o.rebuild_fraction;
  auto owned = std::make_unique<Billet3D>(p);
  Billet3D& b = *owned;
  const PackingResult3D pr = b.pack();
  std::printf(
      "\n%s: %u spheres at %.2f, r = %.4g mm, cylinder R = %.3g mm, H = %.3g mm, to %.0f %% at "
      "%.3g m/s, dt = %.3g s, cells every %u step(s)%s\n  packing: %llu steps, %.2f s, max "
      "overlap %.2e r, converged %d\n",
      name(model), o.count, pr.solid_fraction, pr.minor_semi_axis * 1e3, p.radius * 1e3,
      p.height * 1e3, 100 * p.final_reduction, p.die_speed, b.engine().time_step(), o.interval,
      model == lq::PressureModel::kVolumeConstancy
          ? (", K = " + std::to_string(p.liquid.bulk_modulus) +
             " Pa, K_g = " + std::to_string(p.liquid.global_bulk_modulus) + " Pa")
                .c_str()
          : "",
      static_cast<unsigned long long>(pr.steps), pr.wall_time, pr.max_overlap, pr.converged);
  std::fflush(stdout);
  b.upset();
  print_history(b);
  print_summary("time", summarise(b));
  std::printf("  last rebuild reason: %s\n", b.cells().stats().rebuild_reason);
  std::fflush(stdout);
  return owned;
}

// 10⁴ spheres: the same billet scaled (the grain size kept), a few increments of the stroke.
void run_large(lq::PressureModel model, const Options& o) {
  Billet3DParams p = thesis_billet_3d(model, o.large, 0.57);
  const double scale = std::cbrt(static_cast<double>(o.large) / 357.0);
  p.radius *= scale;
  p.height *= scale;
  p.final_reduction = 0.5 * o.large_increments / 50.0;  // the first increments of 50 to 50 %
  p.increments = o.large_increments;
  p.update_interval = o.interval;
  p.die_speed = o.speed * scale;  // the same strain rate
  p.engine.packing_max_steps = 20000;
  if (model == lq::PressureModel::kVolumeConstancy) p.liquid.bulk_modulus = o.bulk;
  if (o.mass > 0.0) p.engine.mass_scaling = o.mass;
  Billet3D b(p);
  const PackingResult3D pr = b.pack();
  std::printf(
      "\n%s, %u spheres: R = %.3g mm, H = %.3g mm, to %.1f %% in %u increments, dt = %.3g s\n  "
      "packing: %llu steps, %.1f s, max overlap %.2e r, residual %.1e\n",
      name(model), o.large, p.radius * 1e3, p.height * 1e3, 100 * p.final_reduction, p.increments,
      b.engine().time_step(), static_cast<unsigned long long>(pr.steps), pr.wall_time,
      pr.max_overlap, pr.residual_force);
  std::fflush(stdout);
  b.upset();
  print_history(b);
  print_summary("time", summarise(b));
}

}  // namespace
}  // namespace mushy::dem3d

int main(int argc, char** argv) {
  using namespace mushy::dem3d;
  Options o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--count")
      o.count = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "--increments")
      o.increments = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "--interval")
      o.interval = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "--large")
      o.large = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "--large-increments")
      o.large_increments = static_cast<std::uint32_t>(std::atoi(v));
    else if (k == "--models")
      o.models = v;
    else if (k == "--speed")
      o.speed = std::atof(v);
    else if (k == "--mass")
      o.mass = std::atof(v);
    else if (k == "--free-bulk")
      o.free_bulk = std::atoi(v);
    else if (k == "--topology")
      o.topology = v;
    else if (k == "--rebuild-fraction")
      o.rebuild_fraction = std::atof(v);
    else if (k == "--global")
      o.global = std::atof(v);
    else if (k == "--bulk")
      o.bulk = std::atof(v);
    else {
      std::fprintf(stderr, "unknown option %s\n", argv[i]);
      return 2;
    }
  }
  std::vector<mushy::dem::liquid::PressureModel> models;
  if (o.models != "volume") models.push_back(mushy::dem::liquid::PressureModel::kThesis);
  if (o.models != "thesis") models.push_back(mushy::dem::liquid::PressureModel::kVolumeConstancy);
  try {
    std::vector<std::unique_ptr<Billet3D>> runs;
    for (auto m : models) runs.push_back(run_case(m, o));
    std::vector<const Billet3D*> view;
    for (const auto& r : runs) view.push_back(r.get());
    print_side_by_side(view);
    if (o.large > 0)
      for (auto m : models) run_large(m, o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "billet3d_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
