// An independent largest axis-parallel rectangle inside a polygon, for the crop tests: the
// polygon rasterised on an n x n grid of its bounding box (a cell is in when its centre is, by
// the even-odd rule), then the largest rectangle of in-cells by the row-histogram method
// (exact on the grid). It shares nothing with dem_service/metrics/crop.cc.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace mushy::testing {

struct BrutePoint {
  double x, y;
};

// Even-odd rule.
inline bool inside(const std::vector<BrutePoint>& poly, double x, double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const BrutePoint a = poly[i], b = poly[j];
    if ((a.y > y) != (b.y > y) && x < a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

struct BruteRectangle {
  double area = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double cell_w = 0, cell_h = 0;  // the grid's resolution
};

inline BruteRectangle brute_force_rectangle(const std::vector<BrutePoint>& poly, std::size_t n) {
  double xlo = poly[0].x, xhi = xlo, ylo = poly[0].y, yhi = ylo;
  for (const auto& p : poly) {
    xlo = std::min(xlo, p.x);
    xhi = std::max(xhi, p.x);
    ylo = std::min(ylo, p.y);
    yhi = std::max(yhi, p.y);
  }
  const double w = (xhi - xlo) / static_cast<double>(n), h = (yhi - ylo) / static_cast<double>(n);
  BruteRectangle best;
  best.cell_w = w;
  best.cell_h = h;
  std::vector<std::size_t> height(n, 0);
  for (std::size_t row = 0; row < n; ++row) {
    const double y = ylo + (static_cast<double>(row) + 0.5) * h;
    for (std::size_t c = 0; c < n; ++c)
      height[c] = inside(poly, xlo + (static_cast<double>(c) + 0.5) * w, y) ? height[c] + 1 : 0;
    // Largest rectangle under the histogram of column heights ending at this row.
    std::vector<std::size_t> stack;
    for (std::size_t c = 0; c <= n; ++c) {
      const std::size_t hc = c < n ? height[c] : 0;
      while (!stack.empty() && height[stack.back()] >= hc) {
        const std::size_t top = stack.back();
        stack.pop_back();
        const std::size_t left = stack.empty() ? 0 : stack.back() + 1;
        const double area =
            static_cast<double>(height[top]) * h * static_cast<double>(c - left) * w;
        if (area > best.area) {
          best.area = area;
          best.x0 = xlo + static_cast<double>(left) * w;
          best.x1 = xlo + static_cast<double>(c) * w;
          best.y1 = ylo + static_cast<double>(row + 1) * h;
          best.y0 = best.y1 - static_cast<double>(height[top]) * h;
        }
      }
      if (c < n) stack.push_back(c);
    }
  }
  return best;
}

}  // namespace mushy::testing
