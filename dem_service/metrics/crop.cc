#include "dem_service/metrics/crop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace mushy::dem {
namespace {

// The widest interval of the polygon's section at height y (empty when lo > hi).
void section(const std::vector<Vec2>& poly, double y, double& lo, double& hi) {
  std::vector<double> xs;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    if ((a.y <= y && b.y > y) || (b.y <= y && a.y > y))
      xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
  }
  std::sort(xs.begin(), xs.end());
  lo = 1.0;
  hi = 0.0;
  for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
    if (xs[k + 1] - xs[k] > hi - lo) {
      lo = xs[k];
      hi = xs[k + 1];
    }
}

}  // namespace

Rectangle largest_inscribed_rectangle(const std::vector<Vec2>& poly, std::size_t samples) {
  if (poly.size() < 3 || samples < 2)
    throw std::invalid_argument("largest_inscribed_rectangle: need a polygon and >= 2 samples");
  double ylo = poly[0].y, yhi = poly[0].y;
  for (const Vec2 p : poly) {
    ylo = std::min(ylo, p.y);
    yhi = std::max(yhi, p.y);
  }
  // Heights from the bottom to (just below) the top; the section at the top edge itself is
  // empty by the half-open crossing rule. For a convex polygon the width is a concave function
  // of height, so its minimum over a band is at the band's ends: the search is exact up to the
  // sampling of the rectangle's bottom and top.
  std::vector<double> ys(samples), los(samples), his(samples);
  for (std::size_t k = 0; k < samples; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(samples - 1);
    ys[k] = ylo + std::min(s, 1.0 - 1e-9) * (yhi - ylo);
    section(poly, ys[k], los[k], his[k]);
  }
  Rectangle best{{0, 0}, {0, 0}};
  double best_area = -1.0;
  for (std::size_t i = 0; i < samples; ++i) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (std::size_t j = i; j < samples; ++j) {
      lo = std::max(lo, los[j]);
      hi = std::min(hi, his[j]);
      if (hi <= lo) break;
      const double y0 = ys[i], y1 = ys[j];
      const double area = (hi - lo) * (y1 - y0);
      if (area > best_area) {
        best_area = area;
        best = {{lo, y0}, {hi, y1}};
      }
    }
  }
  return best;
}

double crop_loss(double polygon_area, const Rectangle& r) {
  return polygon_area > 0.0 ? (polygon_area - r.area()) / polygon_area : std::nan("");
}

}  // namespace mushy::dem
