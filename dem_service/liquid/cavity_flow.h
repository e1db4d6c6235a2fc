#pragma once
// The liquid's velocity inside a sealed cavity, so that drag acts on the grain's velocity
// relative to the liquid and not to a liquid at rest (issue 13, defect 2; models.md section 5).
// The liquid moves with the cavity: inside, its velocity is the mean-value interpolation of the
// wall's node velocities (Floater, "Mean value coordinates", CAGD 20, 2003):
//   u(x) = Σ w_i u_i / Σ w_i,   w_i = (tan(α_{i−1}/2) + tan(α_i/2)) / |v_i − x|,
// α_i the angle at x between v_i and v_{i+1}. The weights reproduce linear functions, so the
// field is exact for an affine motion of the cavity (the kinematic backend's homogeneous
// upsetting); it is smooth inside and equals the wall's own velocity on the wall. For a
// barrelled capsule it is an interpolation, not a Stokes solution: its error is that of a
// harmonic-like field against the true flow, unmeasured against a Stokes solve.
//
// Cost: O(nodes) per evaluation (a square root and a few products per node).
#include <cstddef>
#include <vector>

#include "support/vec2.h"

namespace mushy::dem::liquid {

// u at x for the closed polygon `nodes` (either orientation) whose node i moves at velocity[i].
// A point on a node or an edge gets the wall's velocity there. nodes.size() == velocity.size()
// >= 3 is the caller's to ensure.
Vec2 mean_value_velocity(const std::vector<Vec2>& nodes, const std::vector<Vec2>& velocity, Vec2 x);
// The same as one plain loop over the nodes: the reference the fast one equals bit for bit.
Vec2 mean_value_velocity_reference(const std::vector<Vec2>& nodes,
                                   const std::vector<Vec2>& velocity, Vec2 x);

// The same in a meridian half-plane (ρ, z) for an axisymmetric cavity: `nodes` is the profile
// from the axis at the bottom to the axis at the top (its end nodes at ρ = 0), closed along the
// axis. An axisymmetric affine motion (u_ρ = a ρ, u_z = b z + c) is reproduced exactly.
Vec2 meridian_mean_value_velocity(const std::vector<Vec2>& nodes, const std::vector<Vec2>& velocity,
                                  Vec2 rz);

}  // namespace mushy::dem::liquid
