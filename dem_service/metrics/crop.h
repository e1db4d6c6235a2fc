#pragma once
// Crop loss [3.1]: the formed magnet is cropped to the largest axis-aligned rectangle inside
// it; C = (V − V_a) / V.
#include <cstddef>
#include <vector>

#include "support/vec2.h"

namespace mushy::dem {

struct Rectangle {
  Vec2 lo, hi;
  double area() const { return (hi.x - lo.x) * (hi.y - lo.y); }
  bool contains(Vec2 p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
};

// Largest axis-aligned rectangle inside a simple polygon whose horizontal sections are single
// intervals (the magnet's shapes; for a section with several intervals the widest is used).
// The rectangle's bottom and top are searched over `samples` equally spaced heights, so its
// height is resolved to (y_max − y_min)/samples; widths are exact at the sampled heights.
Rectangle largest_inscribed_rectangle(const std::vector<Vec2>& polygon, std::size_t samples);

double crop_loss(double polygon_area, const Rectangle& r);

}  // namespace mushy::dem
