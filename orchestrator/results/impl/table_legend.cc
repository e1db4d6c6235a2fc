#include "orchestrator/results/impl/table_legend.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace mushy::results::internal {
namespace {

// The look of PlotCanvas::legend: 13 px text on 22 px lines, 10 px of padding.
constexpr double kFont = 13, kNoteFont = 11, kRowH = 22, kNoteH = 12, kPad = 10;
constexpr double kSampleW = 30, kSampleGap = 6, kColGap = 16, kInset = 12;

}  // namespace

void add_path_points(PixelPoints& out, const PlotCanvas& c, const std::vector<double>& x,
                     const std::vector<double>& y) {
  bool have = false;
  double x0 = 0, y0 = 0;
  for (std::size_t i = 0; i < std::min(x.size(), y.size()); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      have = false;
      continue;
    }
    const double x1 = c.px(x[i]), y1 = c.py(y[i]);
    if (have) {
      const int n = std::max(1, static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 4));
      for (int s = 1; s < n; ++s) {
        const double t = static_cast<double>(s) / n;
        out.push_back({x0 + t * (x1 - x0), y0 + t * (y1 - y0)});
      }
    }
    out.push_back({x1, y1});
    x0 = x1;
    y0 = y1;
    have = true;
  }
}

TableLegend::TableLegend(const PlotCanvas& c, std::vector<Row> rows) : rows_(std::move(rows)) {
  double note_w = 0;
  std::size_t max_items = 1;
  for (const auto& r : rows_) {
    if (!r.header.empty()) header_w_ = std::max(header_w_, c.text_width(r.header, kFont) + 8);
    if (!r.note.empty()) note_w = std::max(note_w, c.text_width(r.note, kNoteFont));
    max_items = std::max(max_items, r.items.size());
  }
  auto item_w = [&](const Item& it) {
    return kSampleW + kSampleGap + c.text_width(it.label, kFont);
  };
  // The most columns that fit the axes.
  const double room = c.right() - c.left() - 2 * kInset;
  for (std::size_t k = max_items; k >= 1; --k) {
    lines_.clear();
    col_w_.assign(k, 0);
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const auto& items = rows_[r].items;
      std::size_t first = 0;
      do {
        const std::size_t count = std::min(k, items.size() - first);
        for (std::size_t j = 0; j < count; ++j) {
          col_w_[j] = std::max(col_w_[j], item_w(items[first + j]));
        }
        lines_.push_back({r, first, count, first == 0, false});
        first += k;
      } while (first < items.size());
      if (!rows_[r].note.empty()) lines_.push_back({r, 0, 0, false, true});
    }
    double items_w = kColGap * static_cast<double>(k - 1);
    for (double cw : col_w_) items_w += cw;
    w_ = 2 * kPad + header_w_ + std::max(items_w, note_w);
    if (w_ <= room || k == 1) break;
  }
  h_ = kPad;
  for (const auto& l : lines_) h_ += l.note ? kNoteH : kRowH;
}

TableLegend::Placement TableLegend::place(const PlotCanvas& c, const PixelPoints& data,
                                          const std::vector<Corner>& preference) const {
  Placement best;
  best.hidden = SIZE_MAX;
  for (Corner corner : preference) {
    const bool right = corner == Corner::kTopRight || corner == Corner::kBottomRight;
    const bool bottom = corner == Corner::kBottomLeft || corner == Corner::kBottomRight;
    Placement p;
    p.x0 = right ? c.right() - w_ - kInset : c.left() + kInset;
    p.y0 = bottom ? c.bottom() - h_ - kInset : c.top() + kInset;
    p.hidden = static_cast<std::size_t>(
        std::count_if(data.begin(), data.end(), [&](const std::array<double, 2>& q) {
          return q[0] > p.x0 - 4 && q[0] < p.x0 + w_ + 4 && q[1] > p.y0 - 4 && q[1] < p.y0 + h_ + 4;
        }));
    if (p.hidden < best.hidden) best = p;
  }
  return best;
}

void TableLegend::draw_sample(PlotCanvas& c, const Item& it, double x, double yc) const {
  cairo_t* cr = c.cr();
  cairo_save(cr);
  switch (it.sample) {
    case Item::Sample::kBand:
      cairo_rectangle(cr, x, yc - 7, kSampleW, 14);
      set_colour(cr, it.colour, it.band_alpha);
      cairo_fill(cr);
      set_colour(cr, it.colour, 0.6);
      cairo_set_line_width(cr, 1);
      cairo_move_to(cr, x, yc - 7);
      cairo_line_to(cr, x + kSampleW, yc - 7);
      cairo_stroke(cr);
      break;
    case Item::Sample::kTriangle:
      fill_triangle(cr, x + 0.5 * kSampleW, yc + 6, it.colour);
      break;
    case Item::Sample::kRing:
      set_colour(cr, it.colour);
      cairo_set_line_width(cr, it.width);
      cairo_new_path(cr);
      cairo_arc(cr, x + 0.5 * kSampleW, yc, 7, 0, 2 * std::numbers::pi);
      cairo_stroke(cr);
      break;
    case Item::Sample::kErrorBar:
      set_colour(cr, it.colour);
      cairo_set_line_width(cr, 1.4);
      cairo_move_to(cr, x + 0.5 * kSampleW, yc - 8);
      cairo_line_to(cr, x + 0.5 * kSampleW, yc + 8);
      for (double e : {yc - 8, yc + 8}) {
        cairo_move_to(cr, x + 0.5 * kSampleW - 4, e);
        cairo_line_to(cr, x + 0.5 * kSampleW + 4, e);
      }
      cairo_stroke(cr);
      cairo_new_path(cr);
      cairo_arc(cr, x + 0.5 * kSampleW, yc, 4, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
      break;
    case Item::Sample::kLine:
      set_colour(cr, it.colour);
      set_dashed(cr, it.dashed);
      cairo_set_line_width(cr, it.width);
      cairo_move_to(cr, x, yc);
      cairo_line_to(cr, x + kSampleW, yc);
      cairo_stroke(cr);
      set_dashed(cr, false);
      if (it.hollow) {
        hollow_circle(cr, x + 0.5 * kSampleW, yc, 3.5, it.colour);
      } else if (it.marker) {
        cairo_arc(cr, x + 0.5 * kSampleW, yc, 3.5, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
      }
      break;
  }
  cairo_restore(cr);
}

void TableLegend::draw(PlotCanvas& c, Placement at) const {
  cairo_t* cr = c.cr();
  cairo_save(cr);
  cairo_rectangle(cr, at.x0, at.y0, w_, h_);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr);
  set_colour(cr, {0.4, 0.4, 0.4});
  cairo_set_line_width(cr, 1);
  cairo_stroke(cr);
  double y = at.y0 + kPad;
  for (const auto& l : lines_) {
    const Row& row = rows_[l.row];
    if (l.note) {
      set_colour(cr, {0.45, 0.45, 0.45});
      c.text(at.x0 + kPad + header_w_, y + 3.5, row.note, kNoteFont, PlotCanvas::Align::kLeft);
      y += kNoteH;
      continue;
    }
    const double yc = y + 0.5 * kRowH - 4;
    set_colour(cr, {0, 0, 0});
    if (l.header && !row.header.empty()) {
      c.text(at.x0 + kPad, yc + 4.5, row.header, kFont, PlotCanvas::Align::kLeft);
    }
    double x = at.x0 + kPad + header_w_;
    for (std::size_t j = 0; j < l.count; ++j) {
      const Item& it = row.items[l.first + j];
      draw_sample(c, it, x, yc);
      set_colour(cr, {0, 0, 0});
      c.text(x + kSampleW + kSampleGap, yc + 4.5, it.label, kFont, PlotCanvas::Align::kLeft);
      x += col_w_[j] + kColGap;
    }
    y += kRowH;
  }
  cairo_restore(cr);
}

}  // namespace mushy::results::internal
