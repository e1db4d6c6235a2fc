#pragma once
// The two shapes of InterfaceState.coords (protocol version 2): the whole section, a closed
// polygon, in plane strain; the meridian profile (InterfaceState.meridian) in axisymmetry, from
// the axis at the bottom to the axis at the top. Both services and the orchestrator check what
// they are given with this, so a version-1 whole section in an axisymmetric run is refused.
#include <string>

#include "mushy/v1/mushy.pb.h"

namespace mushy::wire {

// Throws std::invalid_argument, naming `where` and what is expected, when `s` is not the kind an
// `axisymmetric` run needs: there, meridian set, at least 2 nodes, ρ ≥ 0 with ρ = 0 exactly at
// the first and last node, counter-clockwise (the profile closed by the axis encloses a positive
// area) and, when segments are given, the m − 1 pairs (k, k + 1); in plane strain, meridian
// unset. A state without coords (no capsule) passes.
void check_interface_kind(const v1::InterfaceState& s, bool axisymmetric, const std::string& where);

}  // namespace mushy::wire
