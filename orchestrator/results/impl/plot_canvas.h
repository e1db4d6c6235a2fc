// A minimal 2D plotting surface over cairo: one axes box with ticks, numbers, labels, a title,
// line series, markers and a legend. Private to mushy_results.
#pragma once

#include <cairo.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "orchestrator/results/colormap.h"

namespace mushy::results::internal {

inline constexpr int kPlotWidth = 900;
inline constexpr int kPlotHeight = 700;

struct Range {
  double lo = 0, hi = 1;
};

// Ticks at 1, 2 or 5 × 10^k inside [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target);
// The finite values' range widened by pad × span on each side (a unit range if none is finite).
Range data_range(const std::vector<double>& values, double pad);

class PlotCanvas {
 public:
  struct Margins {
    double left = 90, right = 40, top = 60, bottom = 75;
  };
  PlotCanvas(int width, int height, Margins margins);
  ~PlotCanvas();
  PlotCanvas(PlotCanvas&& other) noexcept;
  PlotCanvas& operator=(PlotCanvas&&) = delete;
  PlotCanvas(const PlotCanvas&) = delete;
  PlotCanvas& operator=(const PlotCanvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Moves the axes box (a figure of several panels draws one after the other).
  void set_margins(Margins margins);
  void set_range(Range x, Range y);
  // Widens the narrower range so one data unit has the same length on both axes.
  void set_range_equal_aspect(Range x, Range y);
  // Log axes: the ranges and the data given are log10 of the values; draw_axes then ticks and
  // labels the values (at the powers of ten, "1e-3", or at 1, 2, 5 × 10^k over a short range).
  void set_log_axes(bool x, bool y);
  Range x_range() const { return x_; }
  Range y_range() const { return y_; }

  // Data to pixel coordinates (pixel y grows downwards).
  double px(double x) const;
  double py(double y) const;
  double left() const { return m_.left; }
  double right() const { return width_ - m_.right; }
  double top() const { return m_.top; }
  double bottom() const { return height_ - m_.bottom; }

  // Frame, ticks, numbers, labels and title; with `grid`, light grid lines at the ticks (draw
  // the axes first then, so the data lies over the grid).
  void draw_axes(const std::string& title, const std::string& x_label, const std::string& y_label,
                 bool grid);
  void clip_to_area();
  void reset_clip();
  // NaN values break the line.
  void polyline(const std::vector<double>& x, const std::vector<double>& y, Rgb colour,
                double width, bool dashed);
  void markers(const std::vector<double>& x, const std::vector<double>& y, Rgb colour,
               double radius);
  void horizontal_line(double y, Rgb colour, double width, bool dashed);

  struct LegendEntry {
    std::string label;
    Rgb colour;
    bool dashed = false;
    bool marker = false;
  };
  // A boxed legend in the top-left (or bottom-right) corner of the axes.
  void legend(const std::vector<LegendEntry>& entries, bool bottom_right);

  enum class Align { kLeft, kCenter, kRight };
  void text(double x, double y, const std::string& s, double size, Align align, bool bold = false);
  // The advance of `s` in the plots' font at `size` (pixels).
  double text_width(const std::string& s, double size) const;
  void write_png(const std::filesystem::path& path) const;

 private:
  int width_, height_;
  Margins m_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
  Range x_, y_;
  bool log_x_ = false, log_y_ = false;
};

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0);
void set_dashed(cairo_t* cr, bool dashed);
// A circle filled white with a coloured rim (a marker that reads apart from a filled one).
void hollow_circle(cairo_t* cr, double x, double y, double radius, Rgb colour);
// An upward triangle 12 px wide and 11 px high standing on base_y (pixels).
void fill_triangle(cairo_t* cr, double x, double base_y, Rgb colour);
// Tick label with as many decimals as the tick step needs.
std::string tick_label(double value, double step);
// A vertical bar of `map` (over t in [0, 1]) right of the axes, labelled lo..hi (displayed
// units) with ticks and `label` on top: 22 px wide, 30 px right of the axes box.
void colour_bar(PlotCanvas& c, const std::function<Rgb(double)>& map, double lo, double hi,
                const std::string& label);

}  // namespace mushy::results::internal
