#pragma once
// One grain pair of a Verlet list (verlet_list.h) with the contact's history, which the force
// loop reads and writes in place. Plain data: the lists are streamed in the hot loop.
#include <cmath>
#include <cstdint>

namespace mushy::dem {

// Gamma: the tangential spring history, a double in plane strain, a Vec3 in 3D [4.20].
template <class Gamma>
struct PairEntryOf {
  std::uint32_t i = 0, j = 0;  // i < j
  Gamma gamma{};
  double warm = std::nan("");  // warm start of an iterative contact method
  bool touching = false;
};

}  // namespace mushy::dem
