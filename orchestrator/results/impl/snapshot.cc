#include "orchestrator/results/impl/snapshot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace mushy::results::internal {
namespace {

constexpr double kMm = 1e3;  // plot units per metre
constexpr PlotCanvas::Margins kMargins{80, 140, 60, 75};

void colour_bar(PlotCanvas& c) {
  cairo_t* cr = c.cr();
  const double x0 = c.right() + 30, w = 22, y0 = c.top(), y1 = c.bottom();
  const int steps = 200;
  for (int i = 0; i < steps; ++i) {
    const double t0 = static_cast<double>(i) / steps, t1 = static_cast<double>(i + 1) / steps;
    set_colour(cr, viridis(0.5 * (t0 + t1)));
    // Overlap by half a pixel so no white seams show between the strips.
    cairo_rectangle(cr, x0, y1 - t1 * (y1 - y0) - 0.5, w, (t1 - t0) * (y1 - y0) + 1.0);
    cairo_fill(cr);
  }
  set_colour(cr, {0, 0, 0});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, w, y1 - y0);
  cairo_stroke(cr);
  for (int i = 0; i <= 5; ++i) {
    const double t = 0.2 * i, y = y1 - t * (y1 - y0);
    cairo_move_to(cr, x0 + w, y);
    cairo_line_to(cr, x0 + w + 5, y);
    cairo_stroke(cr);
    c.text(x0 + w + 9, y + 4.5, tick_label(t, 0.2), 13, PlotCanvas::Align::kLeft);
  }
  c.text(x0 + 0.5 * w, y0 - 10, "|sin \u03c6|", 14, PlotCanvas::Align::kCenter);
}

}  // namespace

PlotCanvas snapshot_canvas(const FrameData& f) {
  std::vector<double> xs, ys;
  for (size_t i = 0; i < f.interface_nodes(); ++i) {
    xs.push_back(kMm * f.interface[2 * i]);
    ys.push_back(kMm * f.interface[2 * i + 1]);
  }
  for (size_t i = 0; i < f.count; ++i) {
    const double a = kMm * std::max(f.semi_axes[2 * i], f.semi_axes[2 * i + 1]);
    const double x = kMm * f.position[2 * i], y = kMm * f.position[2 * i + 1];
    xs.insert(xs.end(), {x - a, x + a});
    ys.insert(ys.end(), {y - a, y + a});
  }
  PlotCanvas c(kPlotWidth, kPlotHeight, kMargins);
  c.set_range_equal_aspect(data_range(xs, 0.04), data_range(ys, 0.04));
  return c;
}

void render_snapshot(PlotCanvas& c, const FrameData& f,
                     const std::optional<std::array<double, 4>>& crop) {
  cairo_t* cr = c.cr();
  // Pixels per plot unit, equal on both axes.
  const double s = (c.right() - c.left()) / (c.x_range().hi - c.x_range().lo);
  double sum = 0;
  c.clip_to_area();
  for (size_t i = 0; i < f.count; ++i) {
    const double x = kMm * f.position[2 * i], y = kMm * f.position[2 * i + 1];
    const double a = kMm * f.semi_axes[2 * i], b = kMm * f.semi_axes[2 * i + 1];
    sum += f.sin_phi[i];
    if (!(a > 0) || !(b > 0)) continue;
    cairo_save(cr);
    cairo_translate(cr, c.px(x), c.py(y));
    cairo_rotate(cr, -f.angle[i]);  // pixel y points down: a counter-clockwise angle turns back
    cairo_scale(cr, a * s, b * s);
    cairo_new_path(cr);
    cairo_arc(cr, 0, 0, 1, 0, 2 * std::numbers::pi);
    cairo_restore(cr);  // stroke in pixel space so the outline width does not scale
    set_colour(cr, viridis(f.sin_phi[i]));
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.45);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
  }
  if (f.interface_nodes() > 1) {
    cairo_new_path(cr);
    for (size_t i = 0; i < f.interface_nodes(); ++i) {
      cairo_line_to(cr, c.px(kMm * f.interface[2 * i]), c.py(kMm * f.interface[2 * i + 1]));
    }
    cairo_close_path(cr);
    set_colour(cr, {0, 0, 0});
    set_dashed(cr, false);
    cairo_set_line_width(cr, 1.8);
    cairo_stroke(cr);
  }
  if (crop) {
    const auto& r = *crop;
    cairo_rectangle(cr, c.px(kMm * r[0]), c.py(kMm * r[3]), (r[2] - r[0]) * kMm * s,
                    (r[3] - r[1]) * kMm * s);
    set_colour(cr, {0.85, 0.1, 0.1});
    set_dashed(cr, true);
    cairo_set_line_width(cr, 1.8);
    cairo_stroke(cr);
    set_dashed(cr, false);
  }
  c.reset_clip();

  char title[128];
  const double alignment = f.count > 0 ? sum / static_cast<double>(f.count) : std::nan("");
  std::snprintf(title, sizeof title, "Grains at %.1f %% reduction: A = %.3f (%zu grains)",
                100.0 * f.reduction, alignment, f.count);
  c.draw_axes(title, "x (mm)", "y (mm)", false);
  colour_bar(c);
}

}  // namespace mushy::results::internal
