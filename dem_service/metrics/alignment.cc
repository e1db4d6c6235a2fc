#include "dem_service/metrics/alignment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mushy::dem {

double alignment(const Particles& p) {
  if (p.size() == 0) return std::nan("");
  double s = 0.0;
  for (const double t : p.angle) s += sin_phi(t);
  return s / static_cast<double>(p.size());
}

Grid alignment_grid(const Particles& p, std::size_t nx, std::size_t ny, Vec2 lo, Vec2 hi) {
  Grid g{nx,
         ny,
         lo,
         hi,
         std::vector<double>(nx * ny, 0.0),
         std::vector<unsigned>(nx * ny, 0),
         std::vector<double>(nx * ny, 0.0)};
  const double wx = (hi.x - lo.x) / static_cast<double>(nx);
  const double wy = (hi.y - lo.y) / static_cast<double>(ny);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto cx = static_cast<std::ptrdiff_t>(std::floor((p.x[i] - lo.x) / wx));
    const auto cy = static_cast<std::ptrdiff_t>(std::floor((p.y[i] - lo.y) / wy));
    const auto ix = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(cx, 0, nx - 1));
    const auto iy = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(cy, 0, ny - 1));
    g.alignment[iy * nx + ix] += sin_phi(p.angle[i]);
    ++g.count[iy * nx + ix];
    g.solid_fraction[iy * nx + ix] += std::numbers::pi * p.a[i] * p.b[i];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) {
    g.alignment[c] = g.count[c] ? g.alignment[c] / g.count[c] : std::nan("");
    g.solid_fraction[c] /= wx * wy;
  }
  return g;
}

}  // namespace mushy::dem
