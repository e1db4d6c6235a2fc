#pragma once
// Metrics of a 3D packing (spec section 4).
// Degree of grain alignment [2.8, 2.9] in 3D: A = (1/n) Σ |sin φ_i|, φ_i the angle between
// grain i's symmetry (major) axis and the upsetting direction z; |sin φ| = √(1 − e_z²) for the
// unit axis e. A = 1 when every major axis lies in the plane of the dies; for random
// orientations E|sin φ| = ∫₀^π sin²φ dφ / 2 = π/4 [4.27].
#include <cstddef>
#include <vector>

#include "dem_service/particles/particles3d.h"

namespace mushy::dem3d {

double sin_phi(Vec3 axis);
double alignment_3d(const Particles3D& p);

// A over the cells of an nr × nz grid of the meridian half-plane, r ∈ [0, r_max), z ∈ [z_lo,
// z_hi), grains binned by their centre; also the grains' solid fraction of each ring cell
// (grain volumes of the centres in the cell over the cell's volume).
struct GridRZ {
  std::size_t nr = 0, nz = 0;
  double r_max = 0.0, z_lo = 0.0, z_hi = 0.0;
  std::vector<double> alignment;       // row-major, row 0 at the bottom; NaN in an empty cell
  std::vector<double> solid_fraction;  // same layout
  std::vector<unsigned> count;
};
GridRZ alignment_grid_rz(const Particles3D& p, std::size_t nr, std::size_t nz, double r_max,
                         double z_lo, double z_hi);

// ½ m v² + ½ ωᵀ I ω over all grains (mass-scaled masses, as integrated).
double kinetic_energy_3d(const Particles3D& p);
Vec3 linear_momentum_3d(const Particles3D& p);
// Σ (x × m v + L_i) about the origin.
Vec3 angular_momentum_3d(const Particles3D& p);

}  // namespace mushy::dem3d
