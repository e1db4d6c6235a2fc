#include "orchestrator/results/impl/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace mushy::results::internal {
namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrid{0.88, 0.88, 0.88};

double tick_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 5.0}) {
    if (f * mag >= raw) return f * mag;
  }
  return 10.0 * mag;
}

// The ticks of one axis: labelled ones and short unlabelled ones between them.
struct AxisTicks {
  std::vector<double> at;
  std::vector<std::string> labels;
  std::vector<double> minor;
};

AxisTicks linear_ticks(double lo, double hi, int target) {
  AxisTicks t;
  t.at = nice_ticks(lo, hi, target);
  const double step = t.at.size() > 1 ? t.at[1] - t.at[0] : 1.0;
  for (double v : t.at) t.labels.push_back(tick_label(v, step));
  return t;
}

// Ticks of a log10 axis over [lo, hi] (log10 units): labelled at the powers of ten (every
// second or more over a wide range) when three or more lie inside, else at 1, 2, 5 × 10^k
// (1..9 × 10^k if fewer than three of those); minor ticks at the other m × 10^k.
AxisTicks log_ticks(double lo, double hi) {
  AxisTicks t;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return t;
  const int k0 = static_cast<int>(std::floor(lo)), k1 = static_cast<int>(std::ceil(hi));
  const double eps = 1e-9;
  auto inside = [&](int m, int k) {
    const double v = std::log10(static_cast<double>(m)) + k;
    return v >= lo - eps && v <= hi + eps;
  };
  int decades = 0;
  for (int k = k0; k <= k1; ++k) decades += inside(1, k) ? 1 : 0;
  std::vector<std::pair<int, int>> major, minor;  // (mantissa, exponent)
  if (decades >= 3) {
    const int every = std::max(1, (decades + 7) / 8);
    for (int k = k0; k <= k1; ++k) {
      for (int m = 1; m <= 9; ++m) {
        if (!inside(m, k)) continue;
        if (m == 1 && ((k % every) + every) % every == 0) {
          major.emplace_back(m, k);
        } else if (m == 1 || every == 1) {
          minor.emplace_back(m, k);
        }
      }
    }
  } else {
    int in_125 = 0;
    for (int k = k0; k <= k1; ++k) {
      for (int m : {1, 2, 5}) in_125 += inside(m, k) ? 1 : 0;
    }
    for (int k = k0; k <= k1; ++k) {
      for (int m = 1; m <= 9; ++m) {
        if (!inside(m, k)) continue;
        const bool labelled = in_125 < 3 || m == 1 || m == 2 || m == 5;
        (labelled ? major : minor).emplace_back(m, k);
      }
    }
  }
  // Plain numbers when every label lies in 0.01..1000, else all as "2e-3".
  bool plain = true;
  for (const auto& [m, k] : major) plain = plain && k >= -2 && k <= 3;
  for (const auto& [m, k] : major) {
    char buf[32];
    if (plain) {
      std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -k), m * std::pow(10.0, k));
    } else {
      std::snprintf(buf, sizeof buf, "%de%d", m, k);
    }
    t.at.push_back(std::log10(static_cast<double>(m)) + k);
    t.labels.push_back(buf);
  }
  for (const auto& [m, k] : minor) t.minor.push_back(std::log10(static_cast<double>(m)) + k);
  return t;
}

}  // namespace

void set_colour(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void set_dashed(cairo_t* cr, bool dashed) {
  const double dash[] = {8.0, 5.0};
  cairo_set_dash(cr, dash, dashed ? 2 : 0, 0.0);
}

void hollow_circle(cairo_t* cr, double x, double y, double radius, Rgb colour) {
  cairo_save(cr);
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0, 2 * std::numbers::pi);
  set_colour(cr, {1, 1, 1});
  cairo_fill_preserve(cr);
  set_colour(cr, colour);
  set_dashed(cr, false);
  cairo_set_line_width(cr, 1.5);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void fill_triangle(cairo_t* cr, double x, double base_y, Rgb colour) {
  cairo_save(cr);
  set_colour(cr, colour);
  cairo_move_to(cr, x - 6, base_y);
  cairo_line_to(cr, x + 6, base_y);
  cairo_line_to(cr, x, base_y - 11);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_restore(cr);
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  const double step = tick_step(lo, hi, target);
  const double eps = 1e-9 * step;
  for (double t = std::ceil((lo - eps) / step) * step; t <= hi + eps; t += step) {
    ticks.push_back(std::abs(t) < eps ? 0.0 : t);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

Range data_range(const std::vector<double>& values, double pad) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) return {0, 1};
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
    const double half = std::max(0.5 * std::abs(hi), 1e-12) * 0.1 + 1e-12;
    return {lo - half, hi + half};
  }
  const double span = hi - lo;
  return {lo - pad * span, hi + pad * span};
}

// A vertical bar of `map` over [lo, hi] (displayed units) right of the axes, with ticks.
void colour_bar(PlotCanvas& c, const std::function<Rgb(double)>& map, double lo, double hi,
                const std::string& label) {
  cairo_t* cr = c.cr();
  const double x0 = c.right() + 30, w = 22, y0 = c.top(), y1 = c.bottom();
  const int steps = 200;
  for (int i = 0; i < steps; ++i) {
    const double t0 = static_cast<double>(i) / steps, t1 = static_cast<double>(i + 1) / steps;
    set_colour(cr, map(0.5 * (t0 + t1)));
    // Overlap by half a pixel so no white seams show between the strips.
    cairo_rectangle(cr, x0, y1 - t1 * (y1 - y0) - 0.5, w, (t1 - t0) * (y1 - y0) + 1.0);
    cairo_fill(cr);
  }
  set_colour(cr, {0, 0, 0});
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x0, y0, w, y1 - y0);
  cairo_stroke(cr);
  const auto ticks = nice_ticks(lo, hi, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : std::max(hi - lo, 1e-12);
  for (double v : ticks) {
    const double t = (v - lo) / (hi - lo), y = y1 - t * (y1 - y0);
    cairo_move_to(cr, x0 + w, y);
    cairo_line_to(cr, x0 + w + 5, y);
    cairo_stroke(cr);
    c.text(x0 + w + 9, y + 4.5, tick_label(v, step), 13, PlotCanvas::Align::kLeft);
  }
  c.text(x0 + 0.5 * w, y0 - 10, label, 14, PlotCanvas::Align::kCenter);
}

PlotCanvas::PlotCanvas(int width, int height, Margins margins)
    : width_(width), height_(height), m_(margins) {
  surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  if (cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface_);
    throw std::runtime_error("cairo: cannot create a " + std::to_string(width) + " x " +
                             std::to_string(height) + " image");
  }
  cr_ = cairo_create(surface_);
  cairo_set_source_rgb(cr_, 1, 1, 1);
  cairo_paint(cr_);
}

PlotCanvas::~PlotCanvas() {
  if (cr_ != nullptr) cairo_destroy(cr_);
  if (surface_ != nullptr) cairo_surface_destroy(surface_);
}

PlotCanvas::PlotCanvas(PlotCanvas&& o) noexcept
    : width_(o.width_),
      height_(o.height_),
      m_(o.m_),
      surface_(o.surface_),
      cr_(o.cr_),
      x_(o.x_),
      y_(o.y_),
      log_x_(o.log_x_),
      log_y_(o.log_y_) {
  o.surface_ = nullptr;
  o.cr_ = nullptr;
}

void PlotCanvas::set_margins(Margins margins) {
  m_ = margins;
}

void PlotCanvas::set_range(Range x, Range y) {
  x_ = x;
  y_ = y;
}

void PlotCanvas::set_log_axes(bool x, bool y) {
  log_x_ = x;
  log_y_ = y;
}

void PlotCanvas::set_range_equal_aspect(Range x, Range y) {
  const double w = right() - left(), h = bottom() - top();
  const double s = std::min(w / (x.hi - x.lo), h / (y.hi - y.lo));  // pixels per unit
  const double cx = 0.5 * (x.lo + x.hi), cy = 0.5 * (y.lo + y.hi);
  x_ = {cx - 0.5 * w / s, cx + 0.5 * w / s};
  y_ = {cy - 0.5 * h / s, cy + 0.5 * h / s};
}

double PlotCanvas::px(double x) const {
  return left() + (x - x_.lo) / (x_.hi - x_.lo) * (right() - left());
}

double PlotCanvas::py(double y) const {
  return bottom() - (y - y_.lo) / (y_.hi - y_.lo) * (bottom() - top());
}

void PlotCanvas::text(double x, double y, const std::string& s, double size, Align align,
                      bool bold) {
  cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  double x0 = x - ext.x_bearing;
  if (align == Align::kCenter) x0 = x - ext.x_bearing - 0.5 * ext.width;
  if (align == Align::kRight) x0 = x - ext.x_bearing - ext.width;
  cairo_move_to(cr_, x0, y);
  cairo_show_text(cr_, s.c_str());
}

double PlotCanvas::text_width(const std::string& s, double size) const {
  cairo_save(cr_);
  cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr_, s.c_str(), &ext);
  cairo_restore(cr_);
  return ext.x_advance;
}

void PlotCanvas::draw_axes(const std::string& title, const std::string& x_label,
                           const std::string& y_label, bool grid) {
  cairo_save(cr_);
  set_dashed(cr_, false);
  const AxisTicks xt = log_x_ ? log_ticks(x_.lo, x_.hi) : linear_ticks(x_.lo, x_.hi, 8);
  const AxisTicks yt = log_y_ ? log_ticks(y_.lo, y_.hi) : linear_ticks(y_.lo, y_.hi, 7);
  if (grid) {
    cairo_set_line_width(cr_, 1.0);
    set_colour(cr_, kGrid);
    for (double t : xt.at) {
      cairo_move_to(cr_, px(t), top());
      cairo_line_to(cr_, px(t), bottom());
    }
    for (double t : yt.at) {
      cairo_move_to(cr_, left(), py(t));
      cairo_line_to(cr_, right(), py(t));
    }
    cairo_stroke(cr_);
  }

  set_colour(cr_, kBlack);
  cairo_set_line_width(cr_, 1.5);
  cairo_rectangle(cr_, left(), top(), right() - left(), bottom() - top());
  cairo_stroke(cr_);
  cairo_set_line_width(cr_, 1.0);
  for (size_t i = 0; i < xt.at.size(); ++i) {
    cairo_move_to(cr_, px(xt.at[i]), bottom());
    cairo_line_to(cr_, px(xt.at[i]), bottom() + 6);
    cairo_stroke(cr_);
    text(px(xt.at[i]), bottom() + 22, xt.labels[i], 13, Align::kCenter);
  }
  for (size_t i = 0; i < yt.at.size(); ++i) {
    cairo_move_to(cr_, left() - 6, py(yt.at[i]));
    cairo_line_to(cr_, left(), py(yt.at[i]));
    cairo_stroke(cr_);
    text(left() - 10, py(yt.at[i]) + 4.5, yt.labels[i], 13, Align::kRight);
  }
  if (!xt.minor.empty() || !yt.minor.empty()) {
    for (double t : xt.minor) {
      cairo_move_to(cr_, px(t), bottom());
      cairo_line_to(cr_, px(t), bottom() + 3);
    }
    for (double t : yt.minor) {
      cairo_move_to(cr_, left() - 3, py(t));
      cairo_line_to(cr_, left(), py(t));
    }
    cairo_stroke(cr_);
  }
  text(0.5 * (left() + right()), bottom() + 52, x_label, 15, Align::kCenter);
  cairo_save(cr_);
  cairo_translate(cr_, left() - 62, 0.5 * (top() + bottom()));
  cairo_rotate(cr_, -std::numbers::pi / 2);
  text(0, 0, y_label, 15, Align::kCenter);
  cairo_restore(cr_);
  text(0.5 * (left() + right()), top() - 22, title, 17, Align::kCenter, true);
  cairo_restore(cr_);
}

void PlotCanvas::clip_to_area() {
  cairo_save(cr_);
  cairo_rectangle(cr_, left(), top(), right() - left(), bottom() - top());
  cairo_clip(cr_);
}

void PlotCanvas::reset_clip() {
  cairo_restore(cr_);
}

void PlotCanvas::polyline(const std::vector<double>& x, const std::vector<double>& y, Rgb colour,
                          double width, bool dashed) {
  cairo_save(cr_);
  set_colour(cr_, colour);
  set_dashed(cr_, dashed);
  cairo_set_line_width(cr_, width);
  cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
  bool pen_down = false;
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      pen_down = false;
      continue;
    }
    if (pen_down) {
      cairo_line_to(cr_, px(x[i]), py(y[i]));
    } else {
      cairo_move_to(cr_, px(x[i]), py(y[i]));
      pen_down = true;
    }
  }
  cairo_stroke(cr_);
  cairo_restore(cr_);
}

void PlotCanvas::markers(const std::vector<double>& x, const std::vector<double>& y, Rgb colour,
                         double radius) {
  cairo_save(cr_);
  set_colour(cr_, colour);
  for (size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    cairo_new_sub_path(cr_);
    cairo_arc(cr_, px(x[i]), py(y[i]), radius, 0, 2 * std::numbers::pi);
  }
  cairo_fill(cr_);
  cairo_restore(cr_);
}

void PlotCanvas::horizontal_line(double y, Rgb colour, double width, bool dashed) {
  polyline({x_.lo, x_.hi}, {y, y}, colour, width, dashed);
}

void PlotCanvas::legend(const std::vector<LegendEntry>& entries, bool bottom_right) {
  if (entries.empty()) return;
  cairo_save(cr_);
  cairo_select_font_face(cr_, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr_, 13);
  double text_w = 0;
  for (const auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, e.label.c_str(), &ext);
    text_w = std::max(text_w, ext.x_advance);
  }
  const double line = 22, sample = 36, pad = 10;
  const double w = pad + sample + 8 + text_w + pad;
  const double h = pad + line * static_cast<double>(entries.size());
  const double x0 = bottom_right ? right() - w - 12 : left() + 12;
  const double y0 = bottom_right ? bottom() - h - 12 : top() + 12;
  cairo_rectangle(cr_, x0, y0, w, h);
  cairo_set_source_rgba(cr_, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr_);
  set_colour(cr_, {0.4, 0.4, 0.4});
  cairo_set_line_width(cr_, 1);
  cairo_stroke(cr_);
  for (size_t i = 0; i < entries.size(); ++i) {
    const auto& e = entries[i];
    const double yc = y0 + pad + line * (static_cast<double>(i) + 0.5) - 4;
    set_colour(cr_, e.colour);
    set_dashed(cr_, e.dashed);
    cairo_set_line_width(cr_, 2);
    cairo_move_to(cr_, x0 + pad, yc);
    cairo_line_to(cr_, x0 + pad + sample, yc);
    cairo_stroke(cr_);
    set_dashed(cr_, false);
    if (e.marker) {
      cairo_arc(cr_, x0 + pad + 0.5 * sample, yc, 3.5, 0, 2 * std::numbers::pi);
      cairo_fill(cr_);
    }
    set_colour(cr_, kBlack);
    text(x0 + pad + sample + 8, yc + 4.5, e.label, 13, Align::kLeft);
  }
  cairo_restore(cr_);
}

void PlotCanvas::write_png(const std::filesystem::path& path) const {
  cairo_surface_flush(surface_);
  const cairo_status_t status = cairo_surface_write_to_png(surface_, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             cairo_status_to_string(status));
  }
}

}  // namespace mushy::results::internal
