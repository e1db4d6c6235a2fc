#pragma once
// The grains' state at an instant, both engines; each engine adds what only its scenes measure
// (Measures2D: the crop and grid of [3.1]; Measures3D: the dies, the cavity's volume).
#include <cstdint>

namespace mushy::dem {

struct Measures {
  double alignment = 0.0;  // A of [4.26]
  double kinetic_energy = 0.0;
  double elastic_energy = 0.0;
  std::uint32_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0, mean_overlap = 0.0;  // fraction of b; the mean over touching pairs
  double solid_fraction = 0.0;                   // NaN without an enclosing wall (3D billet)
};

}  // namespace mushy::dem
