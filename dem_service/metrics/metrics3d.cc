#include "dem_service/metrics/metrics3d.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "dem_service/engine3d/rigid_body.h"

namespace mushy::dem3d {

double sin_phi(Vec3 axis) {
  const double ez = axis.z / norm(axis);
  return std::sqrt(std::max(0.0, 1.0 - ez * ez));
}

double alignment_3d(const Particles3D& p) {
  if (p.size() == 0) return std::nan("");
  double s = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) s += sin_phi(p.axis(i));
  return s / static_cast<double>(p.size());
}

GridRZ alignment_grid_rz(const Particles3D& p, std::size_t nr, std::size_t nz, double r_max,
                         double z_lo, double z_hi) {
  if (nr == 0 || nz == 0 || !(r_max > 0.0) || !(z_hi > z_lo))
    throw std::invalid_argument("alignment_grid_rz: needs nr, nz >= 1, r_max > 0 and z_hi > z_lo");
  GridRZ g{nr, nz, r_max, z_lo, z_hi, {}, {}, {}};
  g.alignment.assign(nr * nz, 0.0);
  g.solid_fraction.assign(nr * nz, 0.0);
  g.count.assign(nr * nz, 0);
  const double dr = r_max / static_cast<double>(nr), dz = (z_hi - z_lo) / static_cast<double>(nz);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i], p.y[i]);
    if (rho >= r_max || p.z[i] < z_lo || p.z[i] >= z_hi) continue;
    const auto ir = std::min(nr - 1, static_cast<std::size_t>(rho / dr));
    const auto iz = std::min(nz - 1, static_cast<std::size_t>((p.z[i] - z_lo) / dz));
    const std::size_t c = iz * nr + ir;
    g.alignment[c] += sin_phi(p.axis(i));
    g.solid_fraction[c] += spheroid_volume(p.a[i], p.b[i]);
    ++g.count[c];
  }
  for (std::size_t iz = 0; iz < nz; ++iz)
    for (std::size_t ir = 0; ir < nr; ++ir) {
      const std::size_t c = iz * nr + ir;
      const double r0 = ir * dr, r1 = r0 + dr;
      g.solid_fraction[c] /= std::numbers::pi * (r1 * r1 - r0 * r0) * dz;
      g.alignment[c] = g.count[c] ? g.alignment[c] / g.count[c] : std::nan("");
    }
  return g;
}

double kinetic_energy_3d(const Particles3D& p) {
  double k = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    k += 0.5 * p.mass[i] * norm2(p.velocity(i)) +
         rotational_energy(p.orientation(i), p.omega(i), p.inertia(i));
  return k;
}

Vec3 linear_momentum_3d(const Particles3D& p) {
  Vec3 m;
  for (std::size_t i = 0; i < p.size(); ++i) m += p.velocity(i) * p.mass[i];
  return m;
}

Vec3 angular_momentum_3d(const Particles3D& p) {
  Vec3 l;
  for (std::size_t i = 0; i < p.size(); ++i)
    l += cross(p.position(i), p.velocity(i) * p.mass[i]) +
         angular_momentum(p.orientation(i), p.omega(i), p.inertia(i));
  return l;
}

}  // namespace mushy::dem3d
