#include "orchestrator/results/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace mushy::results {
namespace {

// viridis at t = 0, 1/9, ..., 1 (the 10-colour palette of matplotlib's viridis), in 0..255.
constexpr std::array<std::array<double, 3>, 10> kAnchors = {{
    {0x44, 0x01, 0x54},
    {0x48, 0x28, 0x78},
    {0x3E, 0x4A, 0x89},
    {0x31, 0x68, 0x8E},
    {0x26, 0x82, 0x8E},
    {0x1F, 0x9E, 0x89},
    {0x35, 0xB7, 0x79},
    {0x6D, 0xCD, 0x59},
    {0xB4, 0xDE, 0x2C},
    {0xFD, 0xE7, 0x25},
}};

// Moreland's cool-warm at t = 0, 1/4, 1/2, 3/4, 1, in 0..255.
constexpr std::array<std::array<double, 3>, 5> kCoolWarm = {{
    {59, 76, 192},
    {141, 176, 254},
    {221, 221, 221},
    {244, 154, 123},
    {180, 4, 38},
}};

template <size_t N>
Rgb interpolate(const std::array<std::array<double, 3>, N>& anchors, double t) {
  if (std::isnan(t)) return {0.5, 0.5, 0.5};
  t = std::clamp(t, 0.0, 1.0);
  const double s = t * static_cast<double>(N - 1);
  const size_t i = std::min(static_cast<size_t>(s), N - 2);
  const double f = s - static_cast<double>(i);
  const auto& a = anchors[i];
  const auto& b = anchors[i + 1];
  return {((1 - f) * a[0] + f * b[0]) / 255.0, ((1 - f) * a[1] + f * b[1]) / 255.0,
          ((1 - f) * a[2] + f * b[2]) / 255.0};
}

}  // namespace

Rgb viridis(double t) {
  return interpolate(kAnchors, t);
}

Rgb cool_warm(double t) {
  return interpolate(kCoolWarm, t);
}

}  // namespace mushy::results
