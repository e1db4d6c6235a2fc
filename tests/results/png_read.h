// An independent reader of the PNGs the plots write (cairo's own loader), for the plot tests:
// pixels and counts of a colour in a box.
#pragma once

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>

#include "orchestrator/results/colormap.h"

namespace mushy::results::testing {

struct Pixel {
  int r, g, b;
};

class Png {
 public:
  explicit Png(const std::filesystem::path& p)
      : s_(cairo_image_surface_create_from_png(p.c_str())) {
    EXPECT_EQ(cairo_surface_status(s_), CAIRO_STATUS_SUCCESS) << p;
    cairo_surface_flush(s_);
  }
  ~Png() { cairo_surface_destroy(s_); }
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;
  int width() const { return cairo_image_surface_get_width(s_); }
  int height() const { return cairo_image_surface_get_height(s_); }
  Pixel at(double x, double y) const {
    const auto* row =
        reinterpret_cast<const uint32_t*>(cairo_image_surface_get_data(s_) +
                                          static_cast<int>(y) * cairo_image_surface_get_stride(s_));
    const uint32_t argb = row[static_cast<int>(x)];  // opaque, so no premultiplication to undo
    return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff),
            static_cast<int>(argb & 0xff)};
  }
  // Pixels within tol (0..255 per channel) of c inside the box [x0, x1) × [y0, y1).
  int count(Rgb c, double tol, double x0, double y0, double x1, double y1) const {
    int n = 0;
    for (int y = static_cast<int>(y0); y < static_cast<int>(y1); ++y) {
      for (int x = static_cast<int>(x0); x < static_cast<int>(x1); ++x) {
        const Pixel p = at(x, y);
        if (std::abs(p.r - 255 * c.r) <= tol && std::abs(p.g - 255 * c.g) <= tol &&
            std::abs(p.b - 255 * c.b) <= tol) {
          ++n;
        }
      }
    }
    return n;
  }
  // Pixels of colour c within `half` px of (x, y).
  int near(Rgb c, double tol, double x, double y, double half) const {
    return count(c, tol, x - half, y - half, x + half + 1, y + half + 1);
  }

 private:
  cairo_surface_t* s_;
};

}  // namespace mushy::results::testing
