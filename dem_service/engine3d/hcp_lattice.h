#pragma once
// Initial disposition of spec section 5: centres on a hexagonal close-packed lattice filling a
// cylinder, random orientations.
#include <cstddef>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "support/random.h"

namespace mushy::dem3d {

// Uniformly distributed rotation (Shoemake 1992, from three uniforms).
Quaternion random_orientation(Random& rng);

// Every HCP site of spacing d (nearest-neighbour distance; layers ABAB at d√(2/3)) whose centre
// lies within ρ ≤ r_max and z_lo ≤ z ≤ z_hi. The lattice is centred on the axis and in z.
std::vector<Vec3> hcp_sites(double d, double r_max, double z_lo, double z_hi);

struct HcpFill {
  std::vector<Vec3> centres;  // n of them
  double spacing = 0.0;       // d of the lattice used
  std::size_t sites = 0;      // lattice sites that fitted (≥ n; the surplus left empty)
};
// n centres in the cylinder ρ ≤ radius − margin, margin ≤ z ≤ height − margin: the largest
// spacing (to 0.5 %) whose lattice holds at least n sites, then n of its sites chosen at random
// (so the vacancies are spread, not gathered at the top). Throws std::invalid_argument when the
// cylinder cannot hold n centres with the margin.
HcpFill hcp_fill_cylinder(std::size_t n, double radius, double height, double margin, Random& rng);

}  // namespace mushy::dem3d
