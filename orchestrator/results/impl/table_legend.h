// A boxed legend laid out as a table, for plots with many series: rows of items (a sample and
// its label) in aligned columns, an optional header column ("time.mass_scaling =") and a grey
// note line under a row. A row wider than the axes wraps. It goes in the corner of the axes
// that hides the fewest data points. Private to mushy_results.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/impl/plot_canvas.h"

namespace mushy::results::internal {

// Pixel points the data pass through (what a legend should not hide).
using PixelPoints = std::vector<std::array<double, 2>>;

// The pixel points of a polyline given in data units, every 4 px along it; NaN breaks it.
void add_path_points(PixelPoints& out, const PlotCanvas& c, const std::vector<double>& x,
                     const std::vector<double>& y);

class TableLegend {
 public:
  struct Item {
    // kRing: an open circle (a mark around a point); kErrorBar: a point with a capped bar.
    enum class Sample { kLine, kBand, kTriangle, kRing, kErrorBar };
    std::string label;
    Rgb colour;
    Sample sample = Sample::kLine;
    bool dashed = false;
    bool marker = false, hollow = false;  // a filled or a hollow circle on the line
    double width = 2;                     // of the line
    double band_alpha = 0.16;             // of a band's fill
  };
  struct Row {
    std::string header;
    std::vector<Item> items;
    std::string note;
  };
  enum class Corner { kTopLeft, kTopRight, kBottomLeft, kBottomRight };
  struct Placement {
    double x0 = 0, y0 = 0;   // top-left of the box (pixels)
    std::size_t hidden = 0;  // data points under it
  };

  // Lays the rows out to fit the width of c's axes (wrapping the items if need be).
  TableLegend(const PlotCanvas& c, std::vector<Row> rows);
  double width() const { return w_; }
  double height() const { return h_; }
  // The corner of `preference` (12 px inside the axes) that hides the fewest of `data`, the
  // first of them on a tie.
  Placement place(const PlotCanvas& c, const PixelPoints& data,
                  const std::vector<Corner>& preference) const;
  void draw(PlotCanvas& c, Placement at) const;

 private:
  struct Line {
    std::size_t row = 0, first = 0, count = 0;  // items [first, first + count) of rows_[row]
    bool header = false, note = false;
  };
  void draw_sample(PlotCanvas& c, const Item& it, double x, double yc) const;

  std::vector<Row> rows_;
  std::vector<Line> lines_;
  std::vector<double> col_w_;
  double header_w_ = 0, w_ = 0, h_ = 0;
};

}  // namespace mushy::results::internal
