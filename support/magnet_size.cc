#include "support/magnet_size.h"

#include <cmath>

namespace mushy {

MagnetSize magnet_at_aspect_ratio(double width, double height, double aspect_ratio,
                                  bool axisymmetric) {
  // h = xi w; plane strain w h = w0 h0, axisymmetric w^2 h = w0^2 h0.
  const double w = axisymmetric ? std::cbrt(width * width * height / aspect_ratio)
                                : std::sqrt(width * height / aspect_ratio);
  return {w, aspect_ratio * w};
}

}  // namespace mushy
