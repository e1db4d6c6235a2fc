#include "orchestrator/results/sweep_surface_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/sweep_plots.h"

namespace mushy::results {
namespace {

using internal::PlotCanvas;
using internal::Range;

constexpr Rgb kFit{0.12, 0.35, 0.70};
constexpr Rgb kCondition{0.55, 0.55, 0.55};
constexpr Rgb kBlack{0, 0, 0};
constexpr double kColumn = 380, kGap = 70, kLeft = 90, kRight = 30;
constexpr int kHeight = 800;

std::string num(double v, const char* fmt) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

// The mean +- se band, then the mean over it.
void band(PlotCanvas& c, const std::vector<double>& x, const std::vector<double>& mean,
          const std::vector<double>& se) {
  cairo_t* cr = c.cr();
  cairo_save(cr);
  bool any = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(se[i])) continue;
    (any ? cairo_line_to : cairo_move_to)(cr, c.px(x[i]), c.py(mean[i] + se[i]));
    any = true;
  }
  for (std::size_t i = x.size(); i-- > 0;)
    if (std::isfinite(se[i])) cairo_line_to(cr, c.px(x[i]), c.py(mean[i] - se[i]));
  if (any) {
    cairo_close_path(cr);
    internal::set_colour(cr, kFit, 0.18);
    cairo_fill(cr);
  }
  cairo_restore(cr);
  c.polyline(x, mean, kFit, 2.0, false);
}

// The optimum: a cross of its location's spread (horizontal) and its prediction's se (vertical).
void optimum_mark(PlotCanvas& c, double x, double dx, double y, double dy) {
  cairo_t* cr = c.cr();
  cairo_save(cr);
  internal::set_colour(cr, internal::kSweepChosenColour);
  cairo_set_line_width(cr, 2);
  if (std::isfinite(dx)) {
    cairo_move_to(cr, c.px(x - dx), c.py(y));
    cairo_line_to(cr, c.px(x + dx), c.py(y));
  }
  if (std::isfinite(dy)) {
    cairo_move_to(cr, c.px(x), c.py(y - dy));
    cairo_line_to(cr, c.px(x), c.py(y + dy));
  }
  cairo_stroke(cr);
  cairo_restore(cr);
  internal::hollow_circle(cr, c.px(x), c.py(y), 6, internal::kSweepChosenColour);
}

Range span(std::vector<double> v, double pad) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  return internal::data_range(v, pad);
}

}  // namespace

std::optional<std::filesystem::path> write_sweep_surface_plot(
    const SweepData& d, const std::filesystem::path& out_dir) {
  if (!d.optimum || d.optimum->profiles.empty() || d.optimum->profiles.size() != d.factors.size() ||
      d.optimum->ranges.size() != d.factors.size())
    return std::nullopt;
  const SweepOptimum& o = *d.optimum;
  const std::size_t n = d.factors.size();
  const int width = static_cast<int>(kLeft + kRight + static_cast<double>(n) * kColumn +
                                     static_cast<double>(n - 1) * kGap);
  PlotCanvas c(width, kHeight, {});
  for (std::size_t k = 0; k < n; ++k) {
    const auto& p = o.profiles[k];
    // Every condition's seed means at its level of this factor (its other factors its own).
    std::vector<double> cx, cc, ca;
    for (const auto& r : d.conditions) {
      if (k >= r.levels.size() || r.completed == 0) continue;
      const double x = std::strtod(r.levels[k].c_str(), nullptr);
      cx.push_back(x);
      cc.push_back(100 * r.crop_loss);
      ca.push_back(r.cropped_alignment);
    }
    std::vector<double> pc, pcs;
    for (std::size_t i = 0; i < p.value.size(); ++i) {
      pc.push_back(100 * p.crop_loss[i]);
      pcs.push_back(100 * p.crop_loss_se[i]);
    }
    const auto [lo, hi] = o.ranges[k];
    const Range xr{lo - 0.04 * (hi - lo), hi + 0.04 * (hi - lo)};
    const double left = kLeft + static_cast<double>(k) * (kColumn + kGap);
    const double right = static_cast<double>(width) - left - kColumn;
    const std::string unit = o.units[k].empty() ? "" : " (" + o.units[k] + ")";
    // C above.
    {
      std::vector<double> ys = cc;
      for (std::size_t i = 0; i < pc.size(); ++i) {
        ys.push_back(pc[i] + (std::isfinite(pcs[i]) ? pcs[i] : 0));
        ys.push_back(pc[i] - (std::isfinite(pcs[i]) ? pcs[i] : 0));
      }
      c.set_margins({left, right, 100, static_cast<double>(kHeight) - 390});
      c.set_range(xr, span(ys, 0.08));
      c.draw_axes(d.factors[k], "", k == 0 ? "crop loss C [3.1] (%)" : "", true);
      c.clip_to_area();
      band(c, p.value, pc, pcs);
      c.markers(cx, cc, kCondition, 4);
      optimum_mark(c, o.values[k], o.spreads[k], 100 * o.crop_loss, 100 * o.crop_loss_se);
      c.reset_clip();
    }
    // Cropped A below.
    {
      std::vector<double> ys = ca;
      for (std::size_t i = 0; i < p.value.size(); ++i) {
        const double se = std::isfinite(p.cropped_alignment_se[i]) ? p.cropped_alignment_se[i] : 0;
        ys.push_back(p.cropped_alignment[i] + se);
        ys.push_back(p.cropped_alignment[i] - se);
      }
      if (d.min_cropped_alignment) ys.push_back(*d.min_cropped_alignment);
      c.set_margins({left, right, 430, static_cast<double>(kHeight) - 690});
      c.set_range(xr, span(ys, 0.08));
      c.draw_axes("", d.factors[k] + unit, k == 0 ? "cropped A [3.3]" : "", true);
      c.clip_to_area();
      band(c, p.value, p.cropped_alignment, p.cropped_alignment_se);
      c.markers(cx, ca, kCondition, 4);
      if (d.min_cropped_alignment)
        c.horizontal_line(*d.min_cropped_alignment, internal::kSweepBoundColour, 1.5, true);
      optimum_mark(c, o.values[k], o.spreads[k], o.cropped_alignment, o.cropped_alignment_se);
      c.reset_clip();
    }
  }
  std::string title = std::filesystem::path(d.sweep_file).filename().string();
  internal::set_colour(c.cr(), kBlack);
  c.text(0.5 * width, 30, title + ": the fitted response surfaces through the optimum", 17,
         PlotCanvas::Align::kCenter, true);
  c.text(0.5 * width, 52,
         "along each factor, the others at the optimum: fit mean (line) +- its standard error "
         "(shaded); grey: each condition's seed mean",
         13, PlotCanvas::Align::kCenter);
  std::string at = "optimum:";
  for (std::size_t k = 0; k < n; ++k)
    at += (k ? "," : "") + std::string(" ") + d.factors[k] + " = " + num(o.values[k], "%.4g") +
          " +- " + num(o.spreads[k], "%.2g") + (o.units[k].empty() ? "" : " " + o.units[k]);
  at += "   C = " + num(100 * o.crop_loss, "%.2f") + " +- " + num(100 * o.crop_loss_se, "%.2f") +
        " %, cropped A = " + num(o.cropped_alignment, "%.3f") + " +- " +
        num(o.cropped_alignment_se, "%.3f") + (o.meets_bound ? "" : " (below the bound)");
  internal::set_colour(c.cr(), internal::kSweepChosenColour);
  c.text(0.5 * width, kHeight - 18, at, 13, PlotCanvas::Align::kCenter);
  const auto path = out_dir / "sweep_surface.png";
  c.write_png(path);
  return path;
}

}  // namespace mushy::results
