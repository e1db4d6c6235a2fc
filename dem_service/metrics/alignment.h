#pragma once
// Degree of grain alignment [2.8, 2.9]: A = (1/n) Σ |sin φ_i|, φ_i the angle between grain i's
// major axis and the upsetting direction (y). With the major axis at angle θ from +x,
// |sin φ| = |cos θ|. Random orientation gives 2/π in 2D [4.26].
#include <cstddef>
#include <vector>

#include "dem_service/particles/particles.h"
#include "support/vec2.h"

namespace mushy::dem {

inline double sin_phi(double angle);
double alignment(const Particles& p);

struct Grid {
  std::size_t nx = 0, ny = 0;
  Vec2 lo, hi;
  std::vector<double> alignment;  // row-major, row 0 at the bottom; NaN in an empty cell
  std::vector<unsigned> count;
  std::vector<double> solid_fraction;  // Σ π a b of the grains binned there / the cell's area
};
// A over the cells of an nx × ny grid spanning [lo, hi], grains binned by their centre (those
// outside go to the nearest edge cell), and each cell's solid fraction by the same binning.
Grid alignment_grid(const Particles& p, std::size_t nx, std::size_t ny, Vec2 lo, Vec2 hi);

}  // namespace mushy::dem

#include <cmath>
inline double mushy::dem::sin_phi(double angle) {
  return std::abs(std::cos(angle));
}
