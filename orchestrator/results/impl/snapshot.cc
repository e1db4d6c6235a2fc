#include "orchestrator/results/impl/snapshot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace mushy::results::internal {
namespace {

constexpr double kMm = 1e3;  // plot units per metre
constexpr PlotCanvas::Margins kMargins{80, 140, 60, 75};
// Bounds of the axes' height of a snapshot (px): a colour bar needs some, a tall billet not more.
constexpr double kMinAxesHeight = 200, kMaxAxesHeight = 900;

bool is_active(uint32_t status) {
  return status <= 1;  // 0 interior, 1 free surface
}

// Flat dies only without a capsule (with one, its cavity wall says enough); inclined dies always.
bool dies_drawn(const FrameData& f) {
  return (f.interface_nodes() < 2 || f.die_angle != 0) && std::isfinite(f.upper_die) &&
         std::isfinite(f.lower_die);
}

}  // namespace

void draw_dies(PlotCanvas& c, double upper_die, double lower_die, double die_angle) {
  cairo_t* cr = c.cr();
  const double t = std::tan(die_angle);
  const double xs[] = {c.x_range().lo, 0.0, c.x_range().hi};  // mm; the kink on the axis x = 0
  set_colour(cr, {0, 0, 0});
  set_dashed(cr, false);
  cairo_set_line_width(cr, 2.0);
  for (double sign : {-1.0, 1.0}) {  // upper: y = upper - |x| tan θ; lower: lower + |x| tan θ
    const double y0 = kMm * (sign < 0 ? upper_die : lower_die);
    cairo_new_path(cr);
    for (double x : xs) cairo_line_to(cr, c.px(x), c.py(y0 + sign * std::abs(x) * t));
    cairo_stroke(cr);
  }
}

Rgb PressureScale::colour(double pressure) const {
  const double t = (pressure - lo) / (hi - lo);
  return diverging ? cool_warm(t) : viridis(t);
}

std::optional<PressureScale> pressure_scale(const FrameData& f) {
  std::vector<double> p;
  bool any_active = false;
  for (size_t i = 0; i < f.liquid_count(); ++i) {
    if (!is_active(f.liquid_status[i])) continue;
    any_active = true;
    if (std::isfinite(f.liquid_pressure[i])) p.push_back(f.liquid_pressure[i]);
  }
  if (!any_active) return std::nullopt;
  PressureScale s;
  const auto [lo_it, hi_it] = std::minmax_element(p.begin(), p.end());
  const double lo = p.empty() ? 0.0 : *lo_it, hi = p.empty() ? 0.0 : *hi_it;
  if (lo < 0 && hi > 0) {
    s.diverging = true;
    const double m = std::max(-lo, hi);
    s.lo = -m;
    s.hi = m;
  } else {
    const Range r = data_range(p, 0.0);  // widens a constant pressure to a small range
    s.lo = r.lo;
    s.hi = r.hi;
  }
  if (std::max(std::abs(lo), std::abs(hi)) < 1e5) {  // below 0.1 MPa: kPa reads better
    s.unit = 1e3;
    s.unit_name = "kPa";
  }
  return s;
}

std::optional<Ellipse> grain_section(const FrameData& f, size_t i) {
  const double a = f.semi_axes[2 * i], b = f.semi_axes[2 * i + 1];
  const Vec3 n{f.axis[3 * i], f.axis[3 * i + 1], f.axis[3 * i + 2]};
  if (!(a > 0) || !(b > 0) || !std::isfinite(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) ||
      !(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0)) {
    return std::nullopt;
  }
  return spheroid_section_y0({f.coord(i, 0), f.coord(i, 1), f.coord(i, 2)}, n, a, b);
}

bool grain_path(const PlotCanvas& c, const FrameData& f, size_t i) {
  cairo_t* cr = c.cr();
  // Pixels per plot unit, equal on both axes.
  const double s = (c.right() - c.left()) / (c.x_range().hi - c.x_range().lo);
  double x = 0, y = 0, a = 0, b = 0, angle = 0;
  if (f.three_d()) {
    const auto e = grain_section(f, i);
    if (!e) return false;
    x = kMm * e->cu;
    y = kMm * e->cv;
    a = kMm * e->a;
    b = kMm * e->b;
    angle = e->angle;
  } else {
    x = kMm * f.position[2 * i];
    y = kMm * f.position[2 * i + 1];
    a = kMm * f.semi_axes[2 * i];
    b = kMm * f.semi_axes[2 * i + 1];
    angle = f.angle[i];
  }
  if (!(a > 0) || !(b > 0)) return false;
  cairo_save(cr);
  cairo_translate(cr, c.px(x), c.py(y));
  cairo_rotate(cr, -angle);  // pixel y points down: a counter-clockwise angle turns back
  cairo_scale(cr, a * s, b * s);
  cairo_new_path(cr);
  cairo_arc(cr, 0, 0, 1, 0, 2 * std::numbers::pi);
  cairo_restore(cr);  // stroke in pixel space so the outline width does not scale
  return true;
}

std::vector<std::array<double, 2>> cell_section(const FrameData& f, size_t i) {
  std::array<Vec3, 4> p;
  for (size_t v = 0; v < 4; ++v) {
    const uint32_t g = f.liquid_cells[4 * i + v];
    p[v] = {f.coord(g, 0), f.coord(g, 1), f.coord(g, 2)};
  }
  return tetrahedron_section_y0(p);
}

std::array<Range, 2> snapshot_extent(const FrameData& f) {
  std::vector<double> xs, ys;
  const std::vector<double> wall = whole_section(f.interface);  // mirrored for display
  for (size_t i = 0; i < wall.size() / 2; ++i) {
    xs.push_back(kMm * wall[2 * i]);
    ys.push_back(kMm * wall[2 * i + 1]);
  }
  for (size_t i = 0; i < f.count; ++i) {
    if (f.three_d()) {  // the grains the section cuts
      const auto e = grain_section(f, i);
      if (!e) continue;
      const double a = kMm * std::max(e->a, e->b);
      xs.insert(xs.end(), {kMm * e->cu - a, kMm * e->cu + a});
      ys.insert(ys.end(), {kMm * e->cv - a, kMm * e->cv + a});
      continue;
    }
    const double a = kMm * std::max(f.semi_axes[2 * i], f.semi_axes[2 * i + 1]);
    const double x = kMm * f.position[2 * i], y = kMm * f.position[2 * i + 1];
    xs.insert(xs.end(), {x - a, x + a});
    ys.insert(ys.end(), {y - a, y + a});
  }
  if (dies_drawn(f)) ys.insert(ys.end(), {kMm * f.upper_die, kMm * f.lower_die});
  return {data_range(xs, 0.04), data_range(ys, 0.04)};
}

PlotCanvas snapshot_canvas(const FrameData& f) {
  const auto [x, y] = snapshot_extent(f);
  // The height follows the magnet's current aspect (a plane-strain magnet at 50 % is four
  // times as wide as high), so the magnet fills the width of the picture.
  const double axes_w = kPlotWidth - kMargins.left - kMargins.right;
  const double axes_h =
      std::clamp(axes_w * (y.hi - y.lo) / (x.hi - x.lo), kMinAxesHeight, kMaxAxesHeight);
  return snapshot_canvas(
      kPlotWidth, static_cast<int>(std::lround(axes_h + kMargins.top + kMargins.bottom)), x, y);
}

PlotCanvas snapshot_canvas(int width, int height, Range x, Range y) {
  PlotCanvas c(width, height, kMargins);
  c.set_range_equal_aspect(x, y);
  return c;
}

void render_snapshot(PlotCanvas& c, const FrameData& f,
                     const std::optional<std::array<double, 4>>& crop) {
  cairo_t* cr = c.cr();
  // Pixels per plot unit, equal on both axes.
  const double s = (c.right() - c.left()) / (c.x_range().hi - c.x_range().lo);
  const auto scale = pressure_scale(f);
  const bool discs = f.all_discs();
  c.clip_to_area();

  // Active liquid cells under the grains; each stroked in its own colour so no seams show.
  size_t active = 0;
  if (scale) {
    for (size_t i = 0; i < f.liquid_count(); ++i) {
      if (!is_active(f.liquid_status[i])) continue;
      cairo_new_path(cr);
      if (f.three_d()) {  // the polygon the plane y = 0 cuts from the tetrahedron
        const auto poly = cell_section(f, i);
        if (poly.empty()) continue;
        for (const auto& p : poly) cairo_line_to(cr, c.px(kMm * p[0]), c.py(kMm * p[1]));
      } else {
        for (int v = 0; v < 3; ++v) {
          const uint32_t g = f.liquid_cells[3 * i + static_cast<size_t>(v)];
          cairo_line_to(cr, c.px(kMm * f.position[2 * g]), c.py(kMm * f.position[2 * g + 1]));
        }
      }
      ++active;
      cairo_close_path(cr);
      set_colour(cr, scale->colour(f.liquid_pressure[i]));
      cairo_fill_preserve(cr);
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
    }
  }

  double sum = 0;
  size_t cut = 0;  // grains drawn (in 3D: those the section cuts)
  for (size_t i = 0; i < f.count; ++i) {
    sum += f.sin_phi[i];
    if (!grain_path(c, f, i)) continue;
    ++cut;
    set_colour(cr, scale || discs ? kGrainNeutral : viridis(f.sin_phi[i]));
    cairo_fill_preserve(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, scale || discs ? 0.7 : 0.45);
    cairo_set_line_width(cr, scale || discs ? 0.8 : 0.6);
    cairo_stroke(cr);
  }
  if (f.interface_nodes() > 1) {
    // An axisymmetric run's meridian profile is drawn with its mirror image (display only).
    const std::vector<double> wall = whole_section(f.interface);
    cairo_new_path(cr);
    for (size_t i = 0; i < wall.size() / 2; ++i)
      cairo_line_to(cr, c.px(kMm * wall[2 * i]), c.py(kMm * wall[2 * i + 1]));
    cairo_close_path(cr);
    set_colour(cr, {0, 0, 0});
    set_dashed(cr, false);
    cairo_set_line_width(cr, 1.8);
    cairo_stroke(cr);
  }
  if (dies_drawn(f)) draw_dies(c, f.upper_die, f.lower_die, f.die_angle);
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

  char title[200];
  const std::string liquid =
      scale ? ", " + std::to_string(active) + " liquid cells" + (f.three_d() ? " cut" : "")
            : std::string();
  if (f.three_d()) {
    const double alignment = f.count > 0 ? sum / static_cast<double>(f.count) : std::nan("");
    if (discs) {
      std::snprintf(title, sizeof title,
                    "Section y = 0 at %.1f %% reduction (%zu spheres, %zu cut%s)",
                    100.0 * f.reduction, f.count, cut, liquid.c_str());
    } else {
      std::snprintf(title, sizeof title,
                    "Section y = 0 at %.1f %% reduction: A = %.3f (%zu spheroids, %zu cut%s)",
                    100.0 * f.reduction, alignment, f.count, cut, liquid.c_str());
    }
  } else if (discs) {
    std::snprintf(title, sizeof title, "Discs at %.1f %% reduction (%zu grains%s)",
                  100.0 * f.reduction, f.count, liquid.c_str());
  } else {
    const double alignment = f.count > 0 ? sum / static_cast<double>(f.count) : std::nan("");
    std::snprintf(title, sizeof title, "Grains at %.1f %% reduction: A = %.3f (%zu grains%s)",
                  100.0 * f.reduction, alignment, f.count, liquid.c_str());
  }
  if (f.three_d()) {
    c.draw_axes(title, "x (mm), section y = 0 through the axis (r with its sign)", "z (mm)", false);
  } else {
    c.draw_axes(title, "x (mm)", "y (mm)", false);
  }
  if (scale) {
    const PressureScale p = *scale;
    colour_bar(
        c, [&p](double t) { return p.diverging ? cool_warm(t) : viridis(t); }, p.lo / p.unit,
        p.hi / p.unit, "p (" + p.unit_name + ")");
  } else if (!discs) {
    colour_bar(c, viridis, 0.0, 1.0, "|sin \u03c6|");
  }
}

}  // namespace mushy::results::internal
