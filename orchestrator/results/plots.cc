#include "orchestrator/results/plots.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <set>

#include "orchestrator/results/impl/fem_plot.h"
#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/snapshot.h"

namespace mushy::results {

using internal::PlotCanvas;
using internal::ResultsFile;

namespace {

constexpr Rgb kBlue{0.12, 0.35, 0.70};
constexpr Rgb kOrange{0.90, 0.45, 0.05};
constexpr Rgb kGrey{0.45, 0.45, 0.45};
constexpr Rgb kRed{0.80, 0.10, 0.10};

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

bool any_finite(const std::vector<double>& v) {
  for (double x : v) {
    if (std::isfinite(x)) return true;
  }
  return false;
}

internal::Range reduction_range(const std::vector<double>& percent) {
  double hi = 0;
  for (double x : percent) {
    if (std::isfinite(x)) hi = std::max(hi, x);
  }
  // A little room on the right so the last marker is not cut by the frame.
  return {0, hi > 0 ? 1.02 * hi : 1};
}

std::string run_label(const ResultsFile& f) {
  const std::string name = f.attribute("run_name");
  return name.empty() ? "" : " (" + name + ")";
}

std::filesystem::path alignment_plot(const ResultsFile& f, const std::filesystem::path& dir) {
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto a = f.metric("alignment");
  const auto ac = f.metric("alignment_cropped");
  // Random orientation: 2/π in plane strain [4.26], π/4 for spheroids in 3D [4.27].
  const bool three_d = f.dimension() == 3;
  const double random = three_d ? std::numbers::pi / 4 : 2.0 / std::numbers::pi;
  std::vector<double> all = a;
  all.insert(all.end(), ac.begin(), ac.end());
  all.push_back(random);

  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range(reduction_range(r), internal::data_range(all, 0.08));
  c.draw_axes("Grain alignment against reduction" + run_label(f), "workpiece height reduction (%)",
              "degree of alignment A", true);
  c.clip_to_area();
  c.horizontal_line(random, kGrey, 1.5, true);
  c.polyline(r, a, kBlue, 2.2, false);
  c.markers(r, a, kBlue, 3.5);
  std::vector<PlotCanvas::LegendEntry> legend{{"A, all grains [2.8]", kBlue, false, true}};
  if (any_finite(ac)) {
    c.polyline(r, ac, kOrange, 2.2, false);
    c.markers(r, ac, kOrange, 3.5);
    legend.push_back({"A, cropped rectangle [3.3]", kOrange, false, true});
  }
  legend.push_back({three_d ? "\u03c0/4, random orientation (3D)" : "2/\u03c0, random orientation",
                    kGrey, true, false});
  c.reset_clip();
  c.legend(legend, false);
  const auto path = dir / "alignment.png";
  c.write_png(path);
  return path;
}

std::optional<std::filesystem::path> pressure_plot(const ResultsFile& f,
                                                   const std::filesystem::path& dir) {
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto pm = scaled(f.metric("magnet_pressure"), 1e-6);
  const auto pi = scaled(f.metric("mean_interface_pressure"), 1e-6);
  if (!any_finite(pm) && !any_finite(pi)) return std::nullopt;
  std::vector<double> all = pm;
  all.insert(all.end(), pi.begin(), pi.end());
  all.push_back(0.0);

  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range(reduction_range(r), internal::data_range(all, 0.08));
  c.draw_axes("Magnet pressure against reduction" + run_label(f), "workpiece height reduction (%)",
              "pressure (MPa)", true);
  c.clip_to_area();
  std::vector<PlotCanvas::LegendEntry> legend;
  if (any_finite(pm)) {
    c.polyline(r, pm, kBlue, 2.2, false);
    c.markers(r, pm, kBlue, 3.5);
    legend.push_back({"magnet pressure, FEM (-\u03bb of [2.7])", kBlue, false, true});
  }
  if (any_finite(pi)) {
    c.polyline(r, pi, kOrange, 2.2, false);
    c.markers(r, pi, kOrange, 3.5);
    legend.push_back({"mean interface pressure, DEM", kOrange, false, true});
  }
  c.reset_clip();
  c.legend(legend, false);
  const auto path = dir / "pressure.png";
  c.write_png(path);
  return path;
}

std::optional<std::filesystem::path> liquid_plot(const ResultsFile& f,
                                                 const std::filesystem::path& dir) {
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto active = f.metric("liquid_active_cells");
  const auto surface = f.metric("liquid_free_surface_cells");
  if (!any_finite(active)) return std::nullopt;
  std::vector<double> all = active;
  all.insert(all.end(), surface.begin(), surface.end());
  all.push_back(0.0);

  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range(reduction_range(r), internal::data_range(all, 0.08));
  c.draw_axes("Liquid cells against reduction" + run_label(f), "workpiece height reduction (%)", "cells",
              true);
  c.clip_to_area();
  c.polyline(r, active, kBlue, 2.2, false);
  c.markers(r, active, kBlue, 3.5);
  std::vector<PlotCanvas::LegendEntry> legend{
      {"active cells (interior + free surface)", kBlue, false, true}};
  if (any_finite(surface)) {
    c.polyline(r, surface, kOrange, 2.2, false);
    c.markers(r, surface, kOrange, 3.5);
    legend.push_back({"free-surface cells", kOrange, false, true});
  }
  c.reset_clip();
  c.legend(legend, false);
  const auto path = dir / "liquid.png";
  c.write_png(path);
  return path;
}

std::optional<std::filesystem::path> volume_plot(const ResultsFile& f,
                                                 const std::filesystem::path& dir) {
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto ratio = internal::billet_volume_ratio(f);
  if (!any_finite(ratio)) return std::nullopt;
  std::vector<double> all = ratio;
  all.push_back(1.0);

  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range(reduction_range(r), internal::data_range(all, 0.08));
  c.draw_axes("Billet volume against reduction" + run_label(f), "workpiece height reduction (%)",
              "V / V₀ (union of the active liquid cells)", true);
  c.clip_to_area();
  c.horizontal_line(1.0, kGrey, 1.5, true);
  c.polyline(r, ratio, kBlue, 2.2, false);
  c.markers(r, ratio, kBlue, 3.5);
  c.reset_clip();
  c.legend({{"billet volume / first recorded", kBlue, false, true},
            {"1, volume kept", kGrey, true, false}},
           true);
  const auto path = dir / "volume.png";
  c.write_png(path);
  return path;
}

// Two-way implicit coupling: iterates per increment against reduction; the increments that did
// not converge (coupling.on_no_convergence = continue) marked in red.
std::optional<std::filesystem::path> coupling_plot(const ResultsFile& f,
                                                   const std::filesystem::path& dir) {
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto its = f.metric("coupling_iterations");
  const auto conv = f.metric("coupling_converged");
  if (!any_finite(its)) return std::nullopt;
  std::vector<double> all = its;
  all.push_back(0.0);
  std::vector<double> rx, fail;
  for (std::size_t k = 0; k < its.size() && k < conv.size() && k < r.size(); ++k)
    if (conv[k] == 0.0) {
      rx.push_back(r[k]);
      fail.push_back(its[k]);
    }
  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range(reduction_range(r), internal::data_range(all, 0.08));
  c.draw_axes("Coupling iterates per increment" + run_label(f), "workpiece height reduction (%)",
              "iterates (FEM + DEM exchanges)", true);
  c.clip_to_area();
  c.polyline(r, its, kBlue, 2.2, false);
  c.markers(r, its, kBlue, 3.5);
  std::vector<PlotCanvas::LegendEntry> legend{{"iterates", kBlue, false, true}};
  if (!fail.empty()) {
    c.markers(rx, fail, kRed, 6.0);
    legend.push_back({"not converged (accepted)", kRed, false, true});
  }
  c.reset_clip();
  c.legend(legend, false);
  const auto path = dir / "coupling.png";
  c.write_png(path);
  return path;
}

// y at x by linear interpolation over the rows where both are finite (x increasing).
double interpolate_finite(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  double x0 = NAN, y0 = NAN;
  for (size_t i = 0; i < std::min(xs.size(), ys.size()); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    if (xs[i] == x) return ys[i];
    if (std::isfinite(x0) && x0 < x && x < xs[i])
      return y0 + (ys[i] - y0) * (x - x0) / (xs[i] - x0);
    x0 = xs[i];
    y0 = ys[i];
  }
  return NAN;
}

// Die load (kN) against the die stroke (mm), the reduction (%) on a top axis; the magnet
// pressure (MPa) in a second panel below when the FEM gives one. Only with a die load.
std::optional<std::filesystem::path> load_stroke_plot(const ResultsFile& f,
                                                      const std::filesystem::path& dir) {
  const auto load = scaled(f.metric("die_load"), 1e-3);
  const auto stroke = scaled(internal::die_stroke(f), 1e3);
  const auto r = scaled(f.metric("reduction"), 100.0);
  const auto pm = scaled(f.metric("magnet_pressure"), 1e-6);
  if (!any_finite(load) || !any_finite(stroke)) return std::nullopt;
  const bool two = any_finite(pm);
  const int height = two ? 900 : internal::kPlotHeight;
  const double top = 110, panel = two ? 320 : height - top - 75;
  internal::Range x_range = internal::data_range(stroke, 0.0);
  x_range = {0, x_range.hi > 0 ? 1.02 * x_range.hi : 1};

  PlotCanvas c(internal::kPlotWidth, height, {90, 40, top, height - top - panel});
  std::vector<double> all = load;
  all.push_back(0.0);
  c.set_range(x_range, internal::data_range(all, 0.08));
  c.draw_axes("", two ? "" : "die stroke (mm)", "die load (kN)", true);
  c.clip_to_area();
  c.polyline(stroke, load, kBlue, 2.2, false);
  c.markers(stroke, load, kBlue, 3.5);
  c.reset_clip();
  c.legend({{"die load, FEM (whole capsule)", kBlue, false, true}}, false);

  // The reduction on the top axis, where the stroke reaches it.
  cairo_t* cr = c.cr();
  internal::set_colour(cr, {0, 0, 0});
  cairo_set_line_width(cr, 1.0);
  const auto rt = internal::nice_ticks(0, internal::data_range(r, 0.0).hi, 6);
  const double step = rt.size() > 1 ? rt[1] - rt[0] : 1.0;
  for (double t : rt) {
    const double x = interpolate_finite(r, stroke, t);
    if (!std::isfinite(x)) continue;
    cairo_move_to(cr, c.px(x), c.top());
    cairo_line_to(cr, c.px(x), c.top() - 6);
    cairo_stroke(cr);
    c.text(c.px(x), c.top() - 11, internal::tick_label(t, step), 13, PlotCanvas::Align::kCenter);
  }
  c.text(0.5 * (c.left() + c.right()), c.top() - 34, "workpiece height reduction (%)", 15,
         PlotCanvas::Align::kCenter);
  c.text(0.5 * (c.left() + c.right()), 32, "Die load against stroke" + run_label(f), 17,
         PlotCanvas::Align::kCenter, true);

  if (two) {
    const double top2 = top + panel + 60;
    c.set_margins({90, 40, top2, height - top2 - panel});
    std::vector<double> p_all = pm;
    p_all.push_back(0.0);
    c.set_range(x_range, internal::data_range(p_all, 0.08));
    c.draw_axes("", "die stroke (mm)", "magnet pressure (MPa)", true);
    c.clip_to_area();
    c.polyline(stroke, pm, kOrange, 2.2, false);
    c.markers(stroke, pm, kOrange, 3.5);
    c.reset_clip();
    c.legend({{"magnet pressure, FEM (-\u03bb of [2.7])", kOrange, false, true}}, false);
  }
  const auto path = dir / "load_stroke.png";
  c.write_png(path);
  return path;
}

// A file name from the reduction in whole percent, with a suffix when taken.
std::string unique_name(const std::string& prefix, double reduction, std::set<std::string>& used) {
  char stem[48];
  std::snprintf(stem, sizeof stem, "%s_%03ld", prefix.c_str(), std::lround(100.0 * reduction));
  std::string file = std::string(stem) + ".png";
  for (int k = 1; used.count(file) > 0; ++k)
    file = std::string(stem) + "_" + std::to_string(k) + ".png";
  used.insert(file);
  return file;
}

}  // namespace

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& h5,
                                               const std::filesystem::path& out_dir) {
  const ResultsFile f(h5);
  std::filesystem::create_directories(out_dir);
  // Grain plots only when there are grains (run.mode = fem-only has none).
  std::vector<std::filesystem::path> written;
  if (f.number_attribute("/setup", "grain_count") > 0) {
    written.push_back(alignment_plot(f, out_dir));
    if (auto p = pressure_plot(f, out_dir)) written.push_back(*p);
  }
  if (auto p = liquid_plot(f, out_dir)) written.push_back(*p);
  if (auto p = volume_plot(f, out_dir)) written.push_back(*p);
  if (auto p = load_stroke_plot(f, out_dir)) written.push_back(*p);
  if (auto p = coupling_plot(f, out_dir)) written.push_back(*p);

  std::set<std::string> used;
  std::vector<internal::FrameData> frames;
  for (const auto& name : f.frame_names()) {
    const auto& frame = frames.emplace_back(f.frame(name));
    const std::string file = unique_name("snapshot", frame.reduction, used);
    auto canvas = internal::snapshot_canvas(frame);
    internal::render_snapshot(canvas, frame, f.crop_rectangle(frame.increment));
    canvas.write_png(out_dir / file);
    written.push_back(out_dir / file);
  }

  const auto mesh_names = f.mesh_names();
  if (!mesh_names.empty()) {
    const auto scale = internal::strain_scale(f);
    for (const auto& name : mesh_names) {
      const auto mesh = f.mesh(name);
      const internal::FrameData* frame = nullptr;
      for (const auto& fr : frames) {
        if (fr.increment == mesh.increment) frame = &fr;
      }
      const std::string file = unique_name("fem_mesh", mesh.reduction, used);
      auto canvas = internal::fem_mesh_canvas(mesh, frame);
      internal::render_fem_mesh(canvas, mesh, frame, f.die_angle(), scale);
      canvas.write_png(out_dir / file);
      written.push_back(out_dir / file);
    }
  }
  return written;
}

}  // namespace mushy::results
