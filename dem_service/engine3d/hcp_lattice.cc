#include "dem_service/engine3d/hcp_lattice.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mushy::dem3d {

Quaternion random_orientation(Random& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
  const double t2 = 2.0 * std::numbers::pi * u2, t3 = 2.0 * std::numbers::pi * u3;
  return Quaternion{s2 * std::cos(t3), s1 * std::sin(t2), s1 * std::cos(t2), s2 * std::sin(t3)};
}

std::vector<Vec3> hcp_sites(double d, double r_max, double z_lo, double z_hi) {
  std::vector<Vec3> out;
  if (!(d > 0.0) || r_max < 0.0 || z_hi < z_lo) return out;
  const double row = d * std::sqrt(3.0) / 2.0, layer = d * std::sqrt(2.0 / 3.0);
  const auto layers = static_cast<long>(std::floor((z_hi - z_lo) / layer)) + 1;
  const double z0 = 0.5 * (z_lo + z_hi) - 0.5 * (layers - 1) * layer;
  const auto nj = static_cast<long>(std::ceil(r_max / row)) + 2;
  const auto ni = static_cast<long>(std::ceil(r_max / d)) + 2;
  for (long k = 0; k < layers; ++k) {
    const double z = z0 + k * layer;
    // B layers sit over the centroids of the A layer's triangles.
    const double ox = (k % 2) ? 0.5 * d : 0.0, oy = (k % 2) ? d / (2.0 * std::sqrt(3.0)) : 0.0;
    for (long j = -nj; j <= nj; ++j)
      for (long i = -ni; i <= ni; ++i) {
        const double x = i * d + ((j % 2 != 0) ? 0.5 * d : 0.0) + ox, y = j * row + oy;
        if (x * x + y * y <= r_max * r_max) out.push_back({x, y, z});
      }
  }
  return out;
}

HcpFill hcp_fill_cylinder(std::size_t n, double radius, double height, double margin, Random& rng) {
  const double r_max = radius - margin, z_lo = margin, z_hi = height - margin;
  if (n == 0 || !(r_max > 0.0) || !(z_hi >= z_lo))
    throw std::invalid_argument("hcp_fill_cylinder: the cylinder (radius " +
                                std::to_string(radius) + ", height " + std::to_string(height) +
                                ") leaves no room for centres with the wall margin " +
                                std::to_string(margin));
  // Start from a spacing certainly too large (one site per cube of the whole volume × 8).
  const double volume = std::numbers::pi * r_max * r_max * (z_hi - z_lo + margin);
  double d = 2.0 * std::cbrt(volume / static_cast<double>(n)) + r_max;
  const double d_min = 1e-3 * d;
  std::vector<Vec3> sites;
  for (;;) {
    sites = hcp_sites(d, r_max, z_lo, z_hi);
    if (sites.size() >= n) break;
    d *= 0.995;
    if (d < d_min)
      throw std::invalid_argument("hcp_fill_cylinder: could not fit " + std::to_string(n) +
                                  " lattice sites in the cylinder");
  }
  HcpFill fill;
  fill.spacing = d;
  fill.sites = sites.size();
  // Partial Fisher–Yates: the first n of a random permutation.
  for (std::size_t i = 0; i < n; ++i) {
    const auto j =
        i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(sites.size() - i));
    std::swap(sites[i], sites[std::min(j, sites.size() - 1)]);
  }
  sites.resize(n);
  fill.centres = std::move(sites);
  return fill;
}

}  // namespace mushy::dem3d
