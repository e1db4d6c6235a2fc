#include "orchestrator/results/sweep_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/table_legend.h"
#include "orchestrator/results/study_plots.h"
#include "orchestrator/results/sweep_surface_plot.h"

namespace mushy::results {

using internal::PixelPoints;
using internal::PlotCanvas;
using internal::Range;
using internal::SweepAxes;
using internal::TableLegend;
using Corner = TableLegend::Corner;
using Item = TableLegend::Item;

namespace {

constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrey{0.45, 0.45, 0.45};
constexpr Rgb kEachCondition{0.66, 0.66, 0.66};
constexpr Rgb kFront{0.12, 0.12, 0.12};
constexpr Rgb kGridLine{0.88, 0.88, 0.88};
constexpr Rgb kChosen = internal::kSweepChosenColour;
constexpr Rgb kBound = internal::kSweepBoundColour;

// sweep_factors.png's frame: the outer margins, the gaps between the panels, its height.
constexpr double kLeft = 90, kRight = 30, kTop = 100, kBottom = 100, kColGap = 30, kRowGap = 40;
constexpr int kFactorsHeight = 780;

// Grid and optimise conditions set every factor: each column shows them all.
bool is_grid(const SweepData& d) {
  return d.strategy != "one-factor";
}

// Everything the plots read, before a file is written.
void check_sweep(const SweepData& d) {
  if (d.factors.empty()) {
    throw std::runtime_error("sweep plots: the sweep has no factors (SweepData::factors is empty)");
  }
  if (d.conditions.empty()) {
    throw std::runtime_error(
        "sweep plots: the sweep has no conditions (SweepData::conditions is empty)");
  }
  for (std::size_t i = 0; i < d.conditions.size(); ++i) {
    const auto& c = d.conditions[i];
    if (c.levels.size() != d.factors.size()) {
      throw std::runtime_error("sweep plots: condition " + std::to_string(i) + " has " +
                               std::to_string(c.levels.size()) +
                               " levels (SweepConditionRecord::levels), SweepData::factors has " +
                               std::to_string(d.factors.size()));
    }
    if (!is_grid(d) && c.stage >= d.factors.size()) {
      throw std::runtime_error("sweep plots: condition " + std::to_string(i) + " is of stage " +
                               std::to_string(c.stage) +
                               " (SweepConditionRecord::stage, 0-based), but the sweep has " +
                               std::to_string(d.factors.size()) + " factor(s)");
    }
  }
  if (d.best && *d.best >= d.conditions.size()) {
    throw std::runtime_error("sweep plots: the chosen condition (SweepData::best) is " +
                             std::to_string(*d.best) + ", but SweepData::conditions has " +
                             std::to_string(d.conditions.size()));
  }
}

std::string title_of(const SweepData& d) {
  std::string name = std::filesystem::path(d.sweep_file).filename().string();
  for (const char* ext : {".toml", ".sweep"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.compare(name.size() - e.size(), e.size(), e) == 0) {
      name.resize(name.size() - e.size());
    }
  }
  return name.empty() ? "sweep" : name;
}

// A condition's levels as a label: the set ones, in factor order.
std::string levels_label(const SweepConditionRecord& c) {
  std::string s;
  for (const auto& l : c.levels) {
    if (!l.empty()) s += (s.empty() ? "" : ", ") + l;
  }
  return s.empty() ? "the case as it is" : s;
}

std::string chosen_label(const SweepData& d) {
  if (!d.best) return "";
  return std::string(d.best_meets_bound ? "chosen: " : "chosen (bound not met): ") +
         levels_label(d.conditions[*d.best]);
}

// The leading number of every level, or nothing if one has none (or two share one): then the
// levels are equally spaced categories.
std::optional<std::vector<double>> leading_numbers(const std::vector<std::string>& levels) {
  if (levels.size() < 2) return std::nullopt;
  std::vector<double> v;
  for (const auto& l : levels) {
    char* end = nullptr;
    const double x = std::strtod(l.c_str(), &end);
    if (end == l.c_str() || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
  }
  auto sorted = v;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return std::nullopt;
  return v;
}

// A point of a plot: its x, C in % and cropped A with their seed spreads (NaN: not shown).
struct Point {
  double x = NAN, c = NAN, c_sd = NAN, a = NAN, a_sd = NAN;
};

Point condition_point(const SweepConditionRecord& r, double x) {
  return {x, 100 * r.crop_loss, 100 * r.crop_loss_spread, r.cropped_alignment,
          r.cropped_alignment_spread};
}

// The mean of the finite values (NaN if none).
double finite_mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v) {
    if (std::isfinite(x)) {
      s += x;
      ++n;
    }
  }
  return n > 0 ? s / n : NAN;
}

// The root mean square of the finite spreads: the typical seed spread of the conditions.
double rms_spread(const std::vector<double>& v) {
  std::vector<double> sq;
  for (double x : v) sq.push_back(x * x);
  return std::sqrt(finite_mean(sq));
}

// ------------------------------------------------------------------ sweep_factors.png

struct Column {
  std::string header;
  std::vector<std::string> levels;
  std::vector<double> positions;
  bool numeric = false;
  std::vector<Point> means;     // the line, in order of x
  std::vector<Point> each;      // grid: each condition's mean
  std::optional<Point> chosen;  // the chosen condition's own point, when in this column
  SweepAxes c_axes, a_axes;
};

Column factor_column(const SweepData& d, std::size_t k) {
  Column col;
  col.header = is_grid(d) ? d.factors[k] : "stage " + std::to_string(k + 1) + ": " + d.factors[k];
  std::vector<std::size_t> in;
  for (std::size_t i = 0; i < d.conditions.size(); ++i) {
    const auto& c = d.conditions[i];
    if (c.levels[k].empty() || (!is_grid(d) && c.stage != k)) continue;
    in.push_back(i);
    if (std::find(col.levels.begin(), col.levels.end(), c.levels[k]) == col.levels.end()) {
      col.levels.push_back(c.levels[k]);
    }
  }
  if (const auto v = leading_numbers(col.levels)) {
    col.positions = *v;
    col.numeric = true;
  } else {
    for (std::size_t j = 0; j < col.levels.size(); ++j)
      col.positions.push_back(static_cast<double>(j));
  }
  auto x_of = [&](const std::string& level) {
    const auto j = std::find(col.levels.begin(), col.levels.end(), level) - col.levels.begin();
    return col.positions[static_cast<std::size_t>(j)];
  };
  for (std::size_t i : in) {
    const auto& c = d.conditions[i];
    const Point p = condition_point(c, x_of(c.levels[k]));
    if (d.best && *d.best == i) col.chosen = p;
    if (is_grid(d)) {
      col.each.push_back(p);
    } else {
      col.means.push_back(p);
    }
  }
  if (is_grid(d)) {
    for (const auto& level : col.levels) {
      std::vector<double> c, c_sd, a, a_sd;
      for (std::size_t i : in) {
        const auto& r = d.conditions[i];
        if (r.levels[k] != level) continue;
        const Point p = condition_point(r, 0);
        c.push_back(p.c);
        c_sd.push_back(p.c_sd);
        a.push_back(p.a);
        a_sd.push_back(p.a_sd);
      }
      col.means.push_back(
          {x_of(level), finite_mean(c), rms_spread(c_sd), finite_mean(a), rms_spread(a_sd)});
    }
  }
  std::stable_sort(col.means.begin(), col.means.end(),
                   [](const Point& p, const Point& q) { return p.x < q.x; });
  return col;
}

// Every value a row's axes must hold: means ± spreads (a missing spread counts as 0).
void add_extent(std::vector<double>& out, double v, double sd) {
  if (!std::isfinite(v)) return;
  const double s = std::isfinite(sd) ? sd : 0;
  out.push_back(v - s);
  out.push_back(v + s);
}

internal::SweepImageSize factors_size(std::size_t n) {
  return {std::max(internal::kPlotWidth, static_cast<int>(kLeft + kRight) + 360 * int(n)),
          kFactorsHeight};
}

std::vector<Column> factors_layout(const SweepData& d) {
  std::vector<Column> cols;
  std::vector<double> cs, as;
  for (std::size_t k = 0; k < d.factors.size(); ++k) {
    cols.push_back(factor_column(d, k));
    const Column& col = cols.back();
    for (const auto* v : {&col.means, &col.each}) {
      for (const Point& p : *v) {
        add_extent(cs, p.c, p.c_sd);
        add_extent(as, p.a, p.a_sd);
      }
    }
  }
  if (d.min_cropped_alignment) as.push_back(*d.min_cropped_alignment);
  const Range cr = internal::data_range(cs, 0.1), ar = internal::data_range(as, 0.1);
  const auto size = factors_size(d.factors.size());
  const double n = static_cast<double>(d.factors.size());
  const double pw = (size.width - kLeft - kRight - kColGap * (n - 1)) / n;
  const double ph = (size.height - kTop - kBottom - kRowGap) / 2;
  for (std::size_t k = 0; k < cols.size(); ++k) {
    Column& col = cols[k];
    Range xr{-0.5, static_cast<double>(std::max<std::size_t>(col.levels.size(), 1)) - 0.5};
    if (col.numeric) xr = internal::data_range(col.positions, 0.1);
    const double left = kLeft + static_cast<double>(k) * (pw + kColGap);
    col.c_axes = {left, kTop, left + pw, kTop + ph, xr.lo, xr.hi, cr.lo, cr.hi};
    col.a_axes = {
        left, kTop + ph + kRowGap, left + pw, kTop + 2 * ph + kRowGap, xr.lo, xr.hi, ar.lo, ar.hi};
  }
  return cols;
}

void use_axes(PlotCanvas& c, const SweepAxes& a) {
  c.set_margins({a.left, c.width() - a.right, a.top, c.height() - a.bottom});
  c.set_range({a.x_lo, a.x_hi}, {a.y_lo, a.y_hi});
}

// A panel's grid, frame and ticks: x at the levels (labelled with their text where they do not
// overlap), y at nice numbers.
void panel_axes(PlotCanvas& c, const Column& col, bool x_labels, bool y_labels) {
  cairo_t* cr = c.cr();
  cairo_save(cr);
  const auto yt = internal::nice_ticks(c.y_range().lo, c.y_range().hi, 6);
  const double step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  cairo_set_line_width(cr, 1);
  internal::set_colour(cr, kGridLine);
  for (double t : yt) {
    cairo_move_to(cr, c.left(), c.py(t));
    cairo_line_to(cr, c.right(), c.py(t));
  }
  for (double x : col.positions) {
    cairo_move_to(cr, c.px(x), c.top());
    cairo_line_to(cr, c.px(x), c.bottom());
  }
  cairo_stroke(cr);
  internal::set_colour(cr, kBlack);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, c.left(), c.top(), c.right() - c.left(), c.bottom() - c.top());
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1);
  for (double t : yt) {
    cairo_move_to(cr, c.left() - 6, c.py(t));
    cairo_line_to(cr, c.left(), c.py(t));
    cairo_stroke(cr);
    if (y_labels) {
      c.text(c.left() - 10, c.py(t) + 4.5, internal::tick_label(t, step), 13,
             PlotCanvas::Align::kRight);
    }
  }
  std::vector<std::size_t> order(col.positions.size());
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return col.positions[a] < col.positions[b]; });
  for (std::size_t j : order) {
    cairo_move_to(cr, c.px(col.positions[j]), c.bottom());
    cairo_line_to(cr, c.px(col.positions[j]), c.bottom() + 6);
    cairo_stroke(cr);
  }
  if (!x_labels) {
    cairo_restore(cr);
    return;
  }
  // One line of labels at 13 px, else at 11 px, else every second one a line lower; within a
  // line a label that would touch the last one drawn is left out.
  auto fits = [&](double size, std::size_t lines) {
    for (std::size_t i = lines; i < order.size(); ++i) {
      const double gap = c.px(col.positions[order[i]]) - c.px(col.positions[order[i - lines]]);
      const double need = 0.5 * (c.text_width(col.levels[order[i]], size) +
                                 c.text_width(col.levels[order[i - lines]], size)) +
                          6;
      if (gap < need) return false;
    }
    return true;
  };
  double size = 13;
  std::size_t lines = 1;
  if (!fits(13, 1)) {
    size = 11;
    if (!fits(11, 1)) lines = 2;
  }
  std::vector<double> last_end(lines, -INFINITY);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::size_t j = order[i], line = i % lines;
    const double x = c.px(col.positions[j]), w = c.text_width(col.levels[j], size);
    if (x - 0.5 * w > last_end[line] + 6) {
      c.text(x, c.bottom() + 21 + 15 * static_cast<double>(line), col.levels[j], size,
             PlotCanvas::Align::kCenter);
      last_end[line] = x + 0.5 * w;
    }
  }
  cairo_restore(cr);
}

// A capped bar from lo to hi (pixels) through (x, y), vertical or horizontal.
void error_bar(cairo_t* cr, double x, double y, double lo, double hi, bool vertical, Rgb colour,
               double alpha) {
  cairo_save(cr);
  internal::set_colour(cr, colour, alpha);
  internal::set_dashed(cr, false);
  cairo_set_line_width(cr, 1.4);
  constexpr double kCap = 4;
  if (vertical) {
    cairo_move_to(cr, x, lo);
    cairo_line_to(cr, x, hi);
    for (double e : {lo, hi}) {
      cairo_move_to(cr, x - kCap, e);
      cairo_line_to(cr, x + kCap, e);
    }
  } else {
    cairo_move_to(cr, lo, y);
    cairo_line_to(cr, hi, y);
    for (double e : {lo, hi}) {
      cairo_move_to(cr, e, y - kCap);
      cairo_line_to(cr, e, y + kCap);
    }
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void ring(cairo_t* cr, double x, double y, double radius, Rgb colour) {
  cairo_save(cr);
  internal::set_colour(cr, colour);
  internal::set_dashed(cr, false);
  cairo_set_line_width(cr, 2.6);
  cairo_new_sub_path(cr);
  cairo_arc(cr, x, y, radius, 0, 2 * 3.14159265358979323846);
  cairo_stroke(cr);
  cairo_restore(cr);
}

// One panel's data: `value` picks C or A (and its spread) of a point.
void panel_series(PlotCanvas& c, const Column& col, Rgb colour,
                  const std::function<std::pair<double, double>(const Point&)>& value,
                  std::optional<double> bound) {
  c.clip_to_area();
  std::vector<double> ex, ey;
  for (const Point& p : col.each) {
    ex.push_back(p.x);
    ey.push_back(value(p).first);
  }
  c.markers(ex, ey, kEachCondition, 3);
  if (bound) c.horizontal_line(*bound, kBound, 1.8, true);
  std::vector<double> x, y;
  for (const Point& p : col.means) {
    const auto [v, sd] = value(p);
    if (!std::isfinite(v)) {
      // Said at the bottom of its level; the line joins the neighbours.
      internal::set_colour(c.cr(), kGrey);
      c.text(c.px(p.x), c.bottom() - 8, "no run", 11, PlotCanvas::Align::kCenter);
      continue;
    }
    x.push_back(p.x);
    y.push_back(v);
    if (std::isfinite(sd) && sd > 0) {
      error_bar(c.cr(), c.px(p.x), 0, c.py(v - sd), c.py(v + sd), true, colour, 1);
    }
  }
  c.polyline(x, y, colour, 2, false);
  c.markers(x, y, colour, 4.5);
  if (col.chosen && std::isfinite(value(*col.chosen).first)) {
    ring(c.cr(), c.px(col.chosen->x), c.py(value(*col.chosen).first), 9, kChosen);
  }
  c.reset_clip();
}

void rotated_label(PlotCanvas& c, double x, double y, const std::string& s) {
  cairo_save(c.cr());
  cairo_translate(c.cr(), x, y);
  cairo_rotate(c.cr(), -0.5 * 3.14159265358979323846);
  internal::set_colour(c.cr(), kBlack);
  c.text(0, 0, s, 15, PlotCanvas::Align::kCenter);
  cairo_restore(c.cr());
}

std::filesystem::path factors_plot(const SweepData& d, const std::filesystem::path& dir) {
  const auto cols = factors_layout(d);
  const auto size = factors_size(d.factors.size());
  PlotCanvas c(size.width, size.height, {});
  cairo_t* cr = c.cr();
  const bool any = std::any_of(cols.begin(), cols.end(), [](const Column& col) {
    return std::any_of(col.means.begin(), col.means.end(),
                       [](const Point& p) { return std::isfinite(p.c) || std::isfinite(p.a); });
  });
  for (std::size_t k = 0; k < cols.size(); ++k) {
    const Column& col = cols[k];
    const Rgb colour = internal::sweep_factor_colour(k);
    use_axes(c, col.c_axes);
    panel_axes(c, col, false, k == 0);
    panel_series(
        c, col, colour,
        [](const Point& p) {
          return std::pair{p.c, p.c_sd};
        },
        std::nullopt);
    internal::set_colour(cr, kBlack);
    c.text(0.5 * (c.left() + c.right()), c.top() - 10, col.header, 14, PlotCanvas::Align::kCenter,
           true);
    use_axes(c, col.a_axes);
    panel_axes(c, col, true, k == 0);
    panel_series(
        c, col, colour,
        [](const Point& p) {
          return std::pair{p.a, p.a_sd};
        },
        d.min_cropped_alignment);
    if (col.levels.empty()) {
      internal::set_colour(cr, kGrey);
      c.text(0.5 * (c.left() + c.right()), c.top() - 0.5 * kRowGap + 5, "no condition sets it", 14,
             PlotCanvas::Align::kCenter);
    }
  }
  const SweepAxes& first = cols.front().c_axes;
  rotated_label(c, first.left - 62, 0.5 * (first.top + first.bottom), "crop loss C [3.1] (%)");
  const SweepAxes& first_a = cols.front().a_axes;
  rotated_label(c, first_a.left - 62, 0.5 * (first_a.top + first_a.bottom), "cropped A [3.3]");
  internal::set_colour(cr, kBlack);
  c.text(0.5 * size.width, 30, title_of(d) + ": crop loss and cropped alignment over each factor",
         17, PlotCanvas::Align::kCenter, true);
  internal::set_colour(cr, kGrey);
  c.text(0.5 * size.width, 52,
         d.strategy == "optimise"
             ? "optimise: every condition the search ran (grey) and the mean at each level "
               "(line); the optimum of the fits in sweep.txt"
         : is_grid(d) ? "grid: at each level the mean over every condition with it (line), each "
                        "condition's mean in grey"
                      : "one factor at a time: each stage at the levels the earlier stages chose",
         13, PlotCanvas::Align::kCenter);
  if (!any) {
    c.text(0.5 * size.width, 0.5 * size.height, "no condition has a completed run", 16,
           PlotCanvas::Align::kCenter);
  }

  // The legend in a strip under the panels, where it hides nothing.
  c.set_margins({kLeft, kRight, kTop, kBottom});
  std::vector<Item> items;
  // A grid level's bar is its conditions' typical (rms) seed spread, not the spread between them.
  items.push_back(
      {is_grid(d) ? "level mean \u00b1 rms of the seed std" : "mean \u00b1 std over the seeds",
       kGrey, Item::Sample::kErrorBar});
  if (is_grid(d)) {
    Item each{"each condition", kEachCondition};
    each.marker = true;
    each.width = 0;
    items.push_back(each);
  }
  if (d.best) {
    Item chosen{chosen_label(d), kChosen, Item::Sample::kRing};
    chosen.width = 2.6;
    items.push_back(chosen);
  }
  if (d.min_cropped_alignment) {
    Item bound{"cropped-A bound " + internal::tick_label(*d.min_cropped_alignment, 0.001), kBound};
    bound.dashed = true;
    bound.width = 1.8;
    items.push_back(bound);
  }
  const TableLegend legend(c, {{"", items, ""}});
  legend.draw(c, {0.5 * (size.width - legend.width()), size.height - legend.height() - 10, 0});
  const auto path = dir / "sweep_factors.png";
  c.write_png(path);
  return path;
}

// ------------------------------------------------------------------ sweep_pareto.png

struct ParetoPoint {
  Point p;
  std::size_t condition = 0;
  Rgb colour;
};

struct ParetoLayout {
  PlotCanvas canvas;
  std::vector<ParetoPoint> points;  // with both means finite
  std::vector<ParetoPoint> front;   // in order of C
  TableLegend legend;
};

PixelPoints pareto_pixels(const PlotCanvas& c, const std::vector<ParetoPoint>& points,
                          const std::vector<ParetoPoint>& front) {
  PixelPoints out;
  for (const auto& q : points) {
    out.push_back({c.px(q.p.x), c.py(q.p.a)});
    const double cs = std::isfinite(q.p.c_sd) ? q.p.c_sd : 0;
    const double as = std::isfinite(q.p.a_sd) ? q.p.a_sd : 0;
    out.push_back({c.px(q.p.x - cs), c.py(q.p.a)});
    out.push_back({c.px(q.p.x + cs), c.py(q.p.a)});
    out.push_back({c.px(q.p.x), c.py(q.p.a - as)});
    out.push_back({c.px(q.p.x), c.py(q.p.a + as)});
    // Where a label may go.
    if (std::find_if(front.begin(), front.end(), [&](const ParetoPoint& f) {
          return f.condition == q.condition;
        }) != front.end()) {
      for (double dx = 10; dx < 90; dx += 16) out.push_back({c.px(q.p.x) + dx, c.py(q.p.a) - 10});
    }
  }
  std::vector<double> fx, fy;
  for (const auto& f : front) {
    fx.push_back(f.p.x);
    fy.push_back(f.p.a);
  }
  internal::add_path_points(out, c, fx, fy);
  return out;
}

std::vector<Corner> pareto_corners() {
  // Least C with the most A lies top left, beyond the front: the likeliest free corner.
  return {Corner::kTopLeft, Corner::kBottomRight, Corner::kTopRight, Corner::kBottomLeft};
}

ParetoLayout pareto_layout(const SweepData& d) {
  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  std::vector<ParetoPoint> points, front;
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < d.conditions.size(); ++i) {
    const auto& r = d.conditions[i];
    const Point p = condition_point(r, 100 * r.crop_loss);
    if (!std::isfinite(p.c) || !std::isfinite(p.a)) continue;
    const Rgb colour = internal::sweep_factor_colour(is_grid(d) ? 0 : r.stage);
    points.push_back({p, i, colour});
    if (r.pareto) front.push_back(points.back());
    add_extent(xs, p.c, p.c_sd);
    add_extent(ys, p.a, p.a_sd);
  }
  std::stable_sort(front.begin(), front.end(),
                   [](const ParetoPoint& a, const ParetoPoint& b) { return a.p.x < b.p.x; });
  if (d.min_cropped_alignment) ys.push_back(*d.min_cropped_alignment);

  std::vector<TableLegend::Row> rows;
  TableLegend::Row conditions{"", {}, ""};
  if (is_grid(d)) {
    Item it{"condition (mean \u00b1 std over the seeds)", internal::sweep_factor_colour(0),
            Item::Sample::kErrorBar};
    conditions.items.push_back(it);
  } else {
    for (std::size_t k = 0; k < d.factors.size(); ++k) {
      conditions.items.push_back({"stage " + std::to_string(k + 1) + ": " + d.factors[k],
                                  internal::sweep_factor_colour(k), Item::Sample::kErrorBar});
    }
    conditions.note = "mean \u00b1 std over the seeds of each condition";
  }
  rows.push_back(conditions);
  TableLegend::Row marks{"", {}, ""};
  Item front_item{"Pareto front", kFront};
  front_item.marker = true;
  front_item.width = 2.4;
  marks.items.push_back(front_item);
  if (d.best) {
    Item chosen{chosen_label(d), kChosen, Item::Sample::kRing};
    chosen.width = 2.6;
    marks.items.push_back(chosen);
  }
  if (d.min_cropped_alignment) {
    Item bound{"bound " + internal::tick_label(*d.min_cropped_alignment, 0.001), kBound};
    bound.dashed = true;
    bound.width = 1.8;
    marks.items.push_back(bound);
  }
  rows.push_back(marks);
  const TableLegend legend(c, std::move(rows));

  // The y range grows upwards (by up to 96 %) until the legend hides no data.
  const Range x = internal::data_range(xs, 0.08), y = internal::data_range(ys, 0.08);
  const double span = y.hi - y.lo;
  Range best = y;
  std::size_t fewest = SIZE_MAX;
  for (int s = 0; s <= 12; ++s) {
    const Range t{y.lo, y.hi + 0.08 * s * span};
    c.set_range(x, t);
    const std::size_t hidden =
        legend.place(c, pareto_pixels(c, points, front), pareto_corners()).hidden;
    if (hidden < fewest) {
      fewest = hidden;
      best = t;
    }
    if (hidden == 0) break;
  }
  c.set_range(x, best);
  return {std::move(c), std::move(points), std::move(front), legend};
}

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// The front's labels: right above, right below, left above or left below each point, the
// first place clear of the axes' edges, the other labels and the points; none if no place is.
void front_labels(PlotCanvas& c, const SweepData& d, const ParetoLayout& l) {
  constexpr double kSize = 12;
  std::vector<Box> taken;
  for (const auto& q : l.points) {
    taken.push_back({c.px(q.p.x) - 5, c.py(q.p.a) - 5, c.px(q.p.x) + 5, c.py(q.p.a) + 5});
  }
  // The front's line too, so no label sits on it.
  PixelPoints path;
  std::vector<double> fx, fy;
  for (const auto& f : l.front) {
    fx.push_back(f.p.x);
    fy.push_back(f.p.a);
  }
  internal::add_path_points(path, c, fx, fy);
  for (const auto& q : path) taken.push_back({q[0] - 2, q[1] - 2, q[0] + 2, q[1] + 2});
  internal::set_colour(c.cr(), kFront);
  for (const auto& f : l.front) {
    const std::string s = levels_label(d.conditions[f.condition]);
    const double w = c.text_width(s, kSize), h = kSize;
    const double x = c.px(f.p.x), y = c.py(f.p.a);
    for (const auto& [dx, dy] :
         {std::pair{9.0, -9.0}, {9.0, 9.0 + h}, {-9.0 - w, -9.0}, std::pair{-9.0 - w, 9.0 + h}}) {
      const Box b{x + dx - 2, y + dy - h - 1, x + dx + w + 2, y + dy + 3};
      if (b.x0 < c.left() || b.x1 > c.right() || b.y0 < c.top() || b.y1 > c.bottom()) continue;
      if (std::any_of(taken.begin(), taken.end(), [&](const Box& t) { return t.overlaps(b); })) {
        continue;
      }
      c.text(x + dx, y + dy, s, kSize, PlotCanvas::Align::kLeft);
      taken.push_back(b);
      break;
    }
  }
}

std::filesystem::path pareto_plot(const SweepData& d, const std::filesystem::path& dir) {
  ParetoLayout l = pareto_layout(d);
  PlotCanvas& c = l.canvas;
  c.draw_axes(title_of(d) + ": cropped A against crop loss C, every condition",
              "crop loss C [3.1] (%), mean over the seeds", "cropped A [3.3], mean over the seeds",
              true);
  c.clip_to_area();
  if (d.min_cropped_alignment) c.horizontal_line(*d.min_cropped_alignment, kBound, 1.8, true);
  for (const auto& q : l.points) {
    const double x = c.px(q.p.x), y = c.py(q.p.a);
    if (std::isfinite(q.p.c_sd) && q.p.c_sd > 0) {
      error_bar(c.cr(), 0, y, c.px(q.p.x - q.p.c_sd), c.px(q.p.x + q.p.c_sd), false, q.colour, 0.7);
    }
    if (std::isfinite(q.p.a_sd) && q.p.a_sd > 0) {
      error_bar(c.cr(), x, 0, c.py(q.p.a - q.p.a_sd), c.py(q.p.a + q.p.a_sd), true, q.colour, 0.7);
    }
  }
  std::vector<double> fx, fy;
  for (const auto& f : l.front) {
    fx.push_back(f.p.x);
    fy.push_back(f.p.a);
  }
  c.polyline(fx, fy, kFront, 2.4, false);
  for (const auto& q : l.points) c.markers({q.p.x}, {q.p.a}, q.colour, 4.5);
  // The front's points larger, with a dark rim.
  for (const auto& f : l.front) {
    c.markers({f.p.x}, {f.p.a}, kFront, 7);
    c.markers({f.p.x}, {f.p.a}, f.colour, 5);
  }
  if (d.best) {
    const auto it = std::find_if(l.points.begin(), l.points.end(),
                                 [&](const ParetoPoint& q) { return q.condition == *d.best; });
    if (it != l.points.end()) ring(c.cr(), c.px(it->p.x), c.py(it->p.a), 12, kChosen);
  }
  front_labels(c, d, l);
  c.reset_clip();
  if (l.points.empty()) {
    internal::set_colour(c.cr(), kGrey);
    c.text(0.5 * (c.left() + c.right()), 0.5 * (c.top() + c.bottom()) + 40,
           "no condition has a completed run", 15, PlotCanvas::Align::kCenter);
  }
  l.legend.draw(c, l.legend.place(c, pareto_pixels(c, l.points, l.front), pareto_corners()));
  const auto path = dir / "sweep_pareto.png";
  c.write_png(path);
  return path;
}

}  // namespace

namespace internal {

Rgb sweep_factor_colour(std::size_t k) {
  return study_knob_colour(k);
}

SweepImageSize sweep_factors_size(std::size_t factors) {
  return factors_size(factors);
}

std::vector<SweepFactorAxes> sweep_factor_axes(const SweepData& d) {
  check_sweep(d);
  std::vector<SweepFactorAxes> out;
  for (const Column& col : factors_layout(d)) {
    out.push_back({col.c_axes, col.a_axes, col.levels, col.positions});
  }
  return out;
}

SweepAxes sweep_pareto_axes(const SweepData& d) {
  check_sweep(d);
  const ParetoLayout l = pareto_layout(d);
  const PlotCanvas& c = l.canvas;
  return {c.left(),       c.top(),        c.right(),      c.bottom(),
          c.x_range().lo, c.x_range().hi, c.y_range().lo, c.y_range().hi};
}

}  // namespace internal

std::vector<std::filesystem::path> write_sweep_plots(const SweepData& d,
                                                     const std::filesystem::path& out_dir) {
  check_sweep(d);
  std::filesystem::create_directories(out_dir);
  std::vector<std::filesystem::path> out = {factors_plot(d, out_dir), pareto_plot(d, out_dir)};
  if (const auto surface = write_sweep_surface_plot(d, out_dir)) out.push_back(*surface);
  return out;
}

}  // namespace mushy::results
