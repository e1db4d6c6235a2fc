#include "orchestrator/results/study_plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/table_legend.h"

namespace mushy::results {

using internal::PixelPoints;
using internal::PlotCanvas;
using internal::Range;
using internal::TableLegend;
using Corner = TableLegend::Corner;

namespace {

constexpr const char* kObservable = "alignment";
// One colour per knob, the first two the run plots' blue and orange; repeated past eight.
constexpr Rgb kKnobColours[] = {{0.12, 0.35, 0.70}, {0.90, 0.45, 0.05}, {0.18, 0.58, 0.22},
                                {0.58, 0.32, 0.72}, {0.80, 0.10, 0.10}, {0.05, 0.60, 0.65},
                                {0.55, 0.38, 0.22}, {0.85, 0.35, 0.62}};
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kWhite{1, 1, 1};
constexpr Rgb kGrey{0.45, 0.45, 0.45};
constexpr double kBandAlpha = internal::kStudyBandAlpha;

Rgb knob_colour(std::size_t k) {
  return internal::study_knob_colour(k);
}

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

std::string level_name(const StudyLevel& l) {
  return l.knob.empty() ? "the base case" : l.knob + " = " + l.level;
}

const ObservableStats& alignment_in(const std::vector<ObservableStats>& obs,
                                    const std::string& owner) {
  for (const auto& o : obs) {
    if (o.name == kObservable) return o;
  }
  std::string names;
  for (const auto& o : obs) names += (names.empty() ? "\"" : ", \"") + o.name + "\"";
  throw std::runtime_error("study plots: " + owner + " has no observable \"" + kObservable +
                           "\" (" + (names.empty() ? "it has none" : "it has " + names) + ")");
}

const ObservableStats& level_alignment(const StudyData& d, std::size_t i) {
  return alignment_in(d.levels[i].observables, "level \"" + level_name(d.levels[i]) + "\"");
}

// The reference's first clause, short enough for a legend row: the whole sentence is in
// study.txt.
std::string legend_reference(const StudyKnob& k) {
  std::string ref = k.reference.substr(0, k.reference.find(';'));
  if (ref.size() > 60) ref = ref.substr(0, 57) + "...";
  return ref;
}

const ObservableStats& reference_alignment(const StudyKnob& k) {
  return alignment_in(k.reference_values,
                      "the reference of knob \"" + k.key + "\" (StudyKnob::reference_values)");
}

void check_curve(const ObservableStats& a, const StudyData& d, const std::string& owner) {
  if (!a.curve_mean.empty() && a.curve_mean.size() != d.reductions.size()) {
    throw std::runtime_error("study plots: " + owner + ": the alignment curve has " +
                             std::to_string(a.curve_mean.size()) +
                             " points, StudyData::reductions has " +
                             std::to_string(d.reductions.size()));
  }
}

// Everything the plots read, before a file is written.
void check_study(const StudyData& d) {
  if (d.levels.empty()) {
    throw std::runtime_error("study plots: the study has no levels (StudyData::levels is empty)");
  }
  if (d.knobs.empty()) {
    throw std::runtime_error("study plots: the study has no knobs (StudyData::knobs is empty)");
  }
  if (d.reductions.empty()) {
    throw std::runtime_error(
        "study plots: the study has no curve points (StudyData::reductions is empty)");
  }
  for (const auto& k : d.knobs) {
    if (k.levels.empty()) {
      throw std::runtime_error("study plots: knob \"" + k.key +
                               "\" has no levels (StudyKnob::levels is empty)");
    }
    for (std::size_t i : k.levels) {
      if (i >= d.levels.size()) {
        throw std::runtime_error("study plots: knob \"" + k.key + "\" names level " +
                                 std::to_string(i) + ", but StudyData::levels has " +
                                 std::to_string(d.levels.size()));
      }
      check_curve(level_alignment(d, i), d, "level \"" + level_name(d.levels[i]) + "\"");
    }
    check_curve(reference_alignment(k), d, "the reference of knob \"" + k.key + "\"");
  }
}

// log10 of a positive finite value; NaN for what a log axis cannot show (0, negative, NaN).
double log10_or_nan(double v) {
  return v > 0 && std::isfinite(v) ? std::log10(v) : NAN;
}

// The finite values' range, at least a decade, with 8 % of room on each side.
Range log_range(const std::vector<double>& logs, Range fallback) {
  double lo = INFINITY, hi = -INFINITY;
  for (double v : logs) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) return fallback;
  if (hi - lo < 1) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5;
    hi = mid + 0.5;
  }
  const double pad = 0.08 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::string title_of(const StudyData& d) {
  return d.case_name.empty() ? "study" : d.case_name;
}

// The y range, widened on the side of the legend's first corner (by up to 96 %) until the
// legend hides no data: with many knobs the legend gets room of its own over the lines.
void fit_legend(PlotCanvas& c, Range x, Range y, const TableLegend& legend,
                const std::function<PixelPoints(const PlotCanvas&)>& points,
                const std::vector<Corner>& preference) {
  const bool up = preference.front() == Corner::kTopLeft || preference.front() == Corner::kTopRight;
  const double span = y.hi - y.lo;
  Range best = y;
  std::size_t fewest = SIZE_MAX;
  for (int s = 0; s <= 12; ++s) {
    const double grow = 0.08 * s * span;
    const Range t = up ? Range{y.lo, y.hi + grow} : Range{y.lo - grow, y.hi};
    c.set_range(x, t);
    const std::size_t hidden = legend.place(c, points(c), preference).hidden;
    if (hidden < fewest) {
      fewest = hidden;
      best = t;
    }
    if (hidden == 0) break;
  }
  c.set_range(x, best);
}

// ------------------------------------------------------------------ study_error.png

// One knob's points in log10 units, each list only where both coordinates can be shown.
struct KnobErrors {
  std::vector<double> curve_x, curve_y, end_x, end_y;
  std::vector<double> spread_x, spread_y;  // the curve spread, by CPU time
  std::vector<double> reference_x;         // CPU time of the reference level
};

KnobErrors knob_errors(const StudyData& d, const StudyKnob& k) {
  KnobErrors e;
  std::vector<std::array<double, 2>> spread;
  for (std::size_t i : k.levels) {
    const StudyLevel& l = d.levels[i];
    const ObservableStats& a = level_alignment(d, i);
    const double x = log10_or_nan(l.cpu_time);
    if (!std::isfinite(x)) continue;
    if (const double y = log10_or_nan(a.curve_error); std::isfinite(y)) {
      e.curve_x.push_back(x);
      e.curve_y.push_back(y);
    }
    if (const double y = log10_or_nan(a.end_error); std::isfinite(y)) {
      e.end_x.push_back(x);
      e.end_y.push_back(y);
    }
    if (const double y = log10_or_nan(a.curve_spread); std::isfinite(y)) spread.push_back({x, y});
    if (l.reference || a.curve_error == 0) e.reference_x.push_back(x);
  }
  std::sort(spread.begin(), spread.end());
  for (const auto& p : spread) {
    e.spread_x.push_back(p[0]);
    e.spread_y.push_back(p[1]);
  }
  return e;
}

// The shaded seed spread: from the bottom of the axes up to the spread at each level (joined
// between levels), 10 px either side of the outer levels so a lone level shows too.
void draw_band(PlotCanvas& c, const KnobErrors& e, Rgb colour) {
  if (e.spread_x.empty()) return;
  cairo_t* cr = c.cr();
  cairo_save(cr);
  const double x_first = c.px(e.spread_x.front()) - 10, x_last = c.px(e.spread_x.back()) + 10;
  auto top_edge = [&] {
    cairo_line_to(cr, x_first, c.py(e.spread_y.front()));
    for (std::size_t i = 0; i < e.spread_x.size(); ++i) {
      cairo_line_to(cr, c.px(e.spread_x[i]), c.py(e.spread_y[i]));
    }
    cairo_line_to(cr, x_last, c.py(e.spread_y.back()));
  };
  cairo_move_to(cr, x_first, c.bottom());
  top_edge();
  cairo_line_to(cr, x_last, c.bottom());
  cairo_close_path(cr);
  internal::set_colour(cr, colour, kBandAlpha);
  cairo_fill(cr);
  // Its top edge, so where the noise ends reads over the other knobs' bands.
  cairo_new_path(cr);
  top_edge();
  internal::set_colour(cr, colour, 0.6);
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  cairo_restore(cr);
}

PixelPoints error_points(const PlotCanvas& c, const std::vector<KnobErrors>& errors) {
  PixelPoints p;
  for (const auto& e : errors) {
    internal::add_path_points(p, c, e.curve_x, e.curve_y);
    internal::add_path_points(p, c, e.end_x, e.end_y);
    internal::add_path_points(p, c, e.spread_x, e.spread_y);
    // The band below it too: a legend over it would hide where the noise ends.
    for (std::size_t i = 0; i < e.spread_x.size(); ++i) {
      for (double y = c.py(e.spread_y[i]) + 8; y < c.bottom(); y += 8) {
        p.push_back({c.px(e.spread_x[i]), y});
      }
    }
    for (double x : e.reference_x) p.push_back({c.px(x), c.bottom() - 6});
  }
  return p;
}

std::vector<TableLegend::Row> error_legend_rows(const StudyData& d,
                                                const std::vector<KnobErrors>& errors) {
  using Item = TableLegend::Item;
  std::vector<TableLegend::Row> rows;
  bool any_end = false, any_reference = false;
  for (std::size_t k = 0; k < d.knobs.size(); ++k) {
    const Rgb colour = knob_colour(k);
    Item line{d.knobs[k].key, colour};
    line.marker = true;
    line.width = 2.2;
    Item band{"seed spread", colour, Item::Sample::kBand};
    band.band_alpha = kBandAlpha;
    const std::string ref = legend_reference(d.knobs[k]);
    rows.push_back({"", {line, band}, ref.empty() ? "" : "reference: " + ref});
    any_end = any_end || !errors[k].end_x.empty();
    any_reference = any_reference || !errors[k].reference_x.empty();
  }
  TableLegend::Row style;
  Item largest{"largest over the curve", kGrey};
  largest.marker = true;
  largest.width = 2.2;
  style.items.push_back(largest);
  if (any_end) {
    Item end{"at the end", kGrey};
    end.dashed = true;
    end.hollow = true;
    end.width = 1.6;
    style.items.push_back(end);
  }
  if (any_reference) {
    style.items.push_back({"reference level (error 0)", kGrey, Item::Sample::kTriangle});
  }
  rows.push_back(style);
  return rows;
}

// Errors fall as the CPU time grows, so the top right is the likeliest free corner.
std::vector<Corner> error_corners() {
  return {Corner::kTopRight, Corner::kTopLeft, Corner::kBottomLeft, Corner::kBottomRight};
}

// study_error.png's axes (log10 units, the legend fitted) and what it draws.
struct ErrorLayout {
  PlotCanvas canvas;
  std::vector<KnobErrors> errors;
  TableLegend legend;
};

ErrorLayout error_layout(const StudyData& d) {
  std::vector<KnobErrors> errors;
  std::vector<double> xs, ys;
  for (const auto& k : d.knobs) {
    for (std::size_t i : k.levels) {
      const ObservableStats& a = level_alignment(d, i);
      xs.push_back(log10_or_nan(d.levels[i].cpu_time));
      for (double v : {a.curve_error, a.end_error, a.curve_spread}) ys.push_back(log10_or_nan(v));
    }
    errors.push_back(knob_errors(d, k));
  }
  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  TableLegend legend(c, error_legend_rows(d, errors));
  fit_legend(
      c, log_range(xs, {0, 1}), log_range(ys, {-4, -1}), legend,
      [&](const PlotCanvas& at) { return error_points(at, errors); }, error_corners());
  c.set_log_axes(true, true);
  return {std::move(c), std::move(errors), std::move(legend)};
}

std::filesystem::path error_plot(const StudyData& d, const std::filesystem::path& dir) {
  ErrorLayout l = error_layout(d);
  PlotCanvas& c = l.canvas;
  c.draw_axes(title_of(d) + ": error of A against CPU time", "mean CPU time of a run (s)",
              "error of A, |A \u2212 A_ref| against the knob's reference", true);
  c.clip_to_area();
  // Bands first, so every line lies over every band.
  for (std::size_t k = 0; k < l.errors.size(); ++k) draw_band(c, l.errors[k], knob_colour(k));
  for (std::size_t k = 0; k < l.errors.size(); ++k) {
    const KnobErrors& e = l.errors[k];
    const Rgb colour = knob_colour(k);
    c.polyline(e.end_x, e.end_y, colour, 1.6, true);
    for (std::size_t i = 0; i < e.end_x.size(); ++i) {
      internal::hollow_circle(c.cr(), c.px(e.end_x[i]), c.py(e.end_y[i]), 3.5, colour);
    }
    c.polyline(e.curve_x, e.curve_y, colour, 2.2, false);
    c.markers(e.curve_x, e.curve_y, colour, 4.0);
  }
  // The reference level has no error to show on a log axis: a mark at its CPU time.
  for (std::size_t k = 0; k < l.errors.size(); ++k) {
    for (double x : l.errors[k].reference_x) {
      internal::fill_triangle(c.cr(), c.px(x), c.bottom(), knob_colour(k));
    }
  }
  c.reset_clip();
  if (error_points(c, l.errors).empty()) {
    internal::set_colour(c.cr(), kGrey);
    c.text(0.5 * (c.left() + c.right()), 0.5 * (c.top() + c.bottom()) + 40,
           "no level has a CPU time and an error or seed spread above 0", 15,
           PlotCanvas::Align::kCenter);
  }
  l.legend.draw(c, l.legend.place(c, error_points(c, l.errors), error_corners()));
  const auto path = dir / "study_error.png";
  c.write_png(path);
  return path;
}

// ------------------------------------------------------------------ study_alignment.png

// A thick dashed line whose dashes leave room for those of the other knobs' references: where
// the references coincide (as they should), each knob's colour still shows in turn.
void interleaved_dashes(PlotCanvas& c, const std::vector<double>& x, const std::vector<double>& y,
                        Rgb colour, std::size_t k, std::size_t knobs) {
  constexpr double kDash = 9;
  cairo_t* cr = c.cr();
  cairo_save(cr);
  const double dash[] = {kDash, kDash * static_cast<double>(std::max<std::size_t>(knobs, 2) - 1)};
  cairo_set_dash(cr, dash, 2, -kDash * static_cast<double>(k));
  internal::set_colour(cr, colour);
  cairo_set_line_width(cr, 3.2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  // One path (NaN breaks it) so the dashes run on along the whole curve.
  bool pen_down = false;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      pen_down = false;
      continue;
    }
    if (pen_down) {
      cairo_line_to(cr, c.px(x[i]), c.py(y[i]));
    } else {
      cairo_move_to(cr, c.px(x[i]), c.py(y[i]));
      pen_down = true;
    }
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
}

std::filesystem::path alignment_plot(const StudyData& d, const std::filesystem::path& dir) {
  using Item = TableLegend::Item;
  std::vector<double> x;
  double x_hi = 0;
  for (double r : d.reductions) {
    x.push_back(100.0 * r);
    if (std::isfinite(r)) x_hi = std::max(x_hi, 100.0 * r);
  }
  // Every curve drawn, and a legend row per knob: "key =" and its levels, least accurate first.
  std::vector<const std::vector<double>*> curves;
  std::vector<double> all;
  std::vector<TableLegend::Row> rows;
  for (std::size_t k = 0; k < d.knobs.size(); ++k) {
    const StudyKnob& knob = d.knobs[k];
    TableLegend::Row row{
        knob.key + " =", {}, knob.reference.empty() ? "" : "reference: " + legend_reference(knob)};
    for (std::size_t j = 0; j < knob.levels.size(); ++j) {
      const auto& m = level_alignment(d, knob.levels[j]).curve_mean;
      curves.push_back(&m);
      all.insert(all.end(), m.begin(), m.end());
      // A level with no curve (no run reached a curve point) stays in the legend, said so.
      Item item{d.levels[knob.levels[j]].level + (any_finite(m) ? "" : " (no curve)"),
                internal::study_level_colour(k, j, knob.levels.size())};
      item.marker = true;
      row.items.push_back(item);
    }
    const auto& ref = reference_alignment(knob).curve_mean;
    if (!ref.empty()) {
      curves.push_back(&ref);
      all.insert(all.end(), ref.begin(), ref.end());
      Item item{"reference", internal::study_reference_colour(k)};
      item.dashed = true;
      item.width = 3.2;
      row.items.push_back(item);
    }
    rows.push_back(std::move(row));
  }

  PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  const TableLegend legend(c, std::move(rows));
  // A rises and flattens with the reduction, so the bottom right is the likeliest free corner.
  const std::vector<Corner> corners{Corner::kBottomRight, Corner::kTopLeft, Corner::kBottomLeft,
                                    Corner::kTopRight};
  auto points = [&](const PlotCanvas& at) {
    PixelPoints p;
    for (const auto* m : curves) internal::add_path_points(p, at, x, *m);
    return p;
  };
  // A little room on the right so the last marker is not cut by the frame.
  fit_legend(c, {0, x_hi > 0 ? 1.02 * x_hi : 1}, internal::data_range(all, 0.08), legend, points,
             corners);
  c.draw_axes(title_of(d) + ": A against reduction, every level", "workpiece height reduction (%)",
              "degree of alignment A (mean over the seeds)", true);
  c.clip_to_area();
  for (std::size_t k = 0; k < d.knobs.size(); ++k) {
    const StudyKnob& knob = d.knobs[k];
    for (std::size_t j = 0; j < knob.levels.size(); ++j) {
      const Rgb shade = internal::study_level_colour(k, j, knob.levels.size());
      const auto& m = level_alignment(d, knob.levels[j]).curve_mean;
      c.polyline(x, m, shade, 1.8, false);
      c.markers(x, m, shade, 2.6);
    }
  }
  // The references over every level's curve.
  for (std::size_t k = 0; k < d.knobs.size(); ++k) {
    const auto& m = reference_alignment(d.knobs[k]).curve_mean;
    interleaved_dashes(c, x, m, internal::study_reference_colour(k), k, d.knobs.size());
  }
  c.reset_clip();
  legend.draw(c, legend.place(c, points(c), corners));
  const auto path = dir / "study_alignment.png";
  c.write_png(path);
  return path;
}

}  // namespace

namespace internal {

Rgb study_knob_colour(std::size_t k) {
  return kKnobColours[k % std::size(kKnobColours)];
}

// From a light tint through the knob's colour to a dark shade, so the order of the levels
// reads without the legend.
Rgb study_level_colour(std::size_t k, std::size_t j, std::size_t n) {
  const Rgb c = study_knob_colour(k);
  const double t = n > 1 ? static_cast<double>(j) / static_cast<double>(n - 1) : 0.5;
  return t < 0.5 ? mix(c, kWhite, 0.55 * (1 - 2 * t)) : mix(c, kBlack, 0.35 * (2 * t - 1));
}

Rgb study_reference_colour(std::size_t k) {
  return mix(study_knob_colour(k), kBlack, 0.6);
}

StudyErrorAxes study_error_axes(const StudyData& d) {
  check_study(d);
  const ErrorLayout l = error_layout(d);
  const Range x = l.canvas.x_range(), y = l.canvas.y_range();
  return {x.lo, x.hi, y.lo, y.hi};
}

}  // namespace internal

std::vector<std::filesystem::path> write_study_plots(const StudyData& d,
                                                     const std::filesystem::path& out_dir) {
  check_study(d);
  std::filesystem::create_directories(out_dir);
  return {error_plot(d, out_dir), alignment_plot(d, out_dir)};
}

}  // namespace mushy::results
