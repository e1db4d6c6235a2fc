#pragma once
// The axisymmetric interface as the 3D engine's revolved wall. An axisymmetric FEM run reports
// its cavity as the section through the axis, both halves (x from −R to R, y the axis); the
// grains' wall is its half x ≥ 0 revolved about the axis (revolved_profile.h), here cut out of
// the closed polygon: from where it crosses the axis at the bottom to where it crosses it at
// the top, counter-clockwise, so that the wall's left normal points into the cavity.
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "support/vec2.h"

namespace mushy::dem {

// Throws std::invalid_argument when the polygon has fewer than 3 nodes, is not closed
// counter-clockwise, or does not cross the axis exactly twice (a section through the axis of a
// simply connected cavity does).
std::vector<Vec2> meridian_profile(const v1::InterfaceState& s);

// The revolved surface's area: Σ π (r_a + r_b) L over the frustums (m²).
double revolved_area(const std::vector<Vec2>& profile);

}  // namespace mushy::dem
