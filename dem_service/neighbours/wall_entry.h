#pragma once
// One grain-wall feature of a Verlet list (verlet_list.h) with the contact's history. What the
// features are is the dimension's (Kind: an enum of the walls' feature kinds, first value 0).
#include <cstdint>

namespace mushy::dem {

template <class Kind, class Gamma>
struct WallEntryOf {
  std::uint32_t grain = 0;
  std::uint32_t feature = 0;  // the index of the feature among those of its kind
  Kind kind{};
  Gamma gamma{};
  bool touching = false;
};

}  // namespace mushy::dem
