#pragma once
// Node-on-die contact of the capsule [2.7], as plain geometry on the nodes (no deal.II): the two
// dies' faces, which boundary nodes touch them (detection and release), the die face each contact
// node stands for, and the regularised friction of a contact node.
//
// The lower die face passes through y = 0 at x_ref (where both dies first touch the capsule:
// the axis for flat and convex dies, the outer edge for concave ones) and is fixed; the upper die
// moves down at the die speed, its face at the current capsule height at x_ref.
#include <array>
#include <vector>

#include "fem_service/backends/dealii/parameters.h"
#include "support/vec2.h"

namespace mushy::fem::capsule::internal {

constexpr int kNoDie = 0, kLowerDie = 1, kUpperDie = 2;

class DieGeometry {
 public:
  explicit DieGeometry(const Parameters& p);
  // y of die `die`'s face at x when the capsule's height is reduced by `reduction`.
  double y(int die, double x, double reduction) const;
  std::array<double, 2> normal(int die) const;  // into the capsule
  std::array<double, 2> tangent(int die) const;
  std::array<double, 2> velocity(int die) const;

 private:
  double angle_, speed_, height_, x_ref_;
};

// Boundary nodes (not on the cavity wall) lying on a die face (within a hair of it) at the start.
std::vector<int> initial_contacts(const std::vector<Vec2>& x, const std::vector<char>& on_boundary,
                                  const std::vector<char>& on_interface, const DieGeometry& dies,
                                  double height);

// A free boundary node that reached a die is put on it (x moved) and marked in contact. Returns
// how many were added.
unsigned detect_new_contacts(std::vector<Vec2>& x, const std::vector<char>& on_boundary,
                             const std::vector<char>& on_interface, std::vector<int>& contact,
                             const DieGeometry& dies, double reduction);

// A contact node whose die force pulls (tensile) leaves the die. Returns how many left.
unsigned release_tensile_nodes(std::vector<int>& contact, const std::vector<double>& node_normal);

// The die face each contact node stands for: half of each boundary edge (i, j) that lies on that
// die (axisymmetric: the edge's half swept around the axis). Edges in the mesh's face order.
void contact_areas(const std::vector<std::array<unsigned, 2>>& boundary_edges,
                   const std::vector<Vec2>& x, const std::vector<int>& contact, bool axisymmetric,
                   double thickness, std::vector<double>& node_area);

// Friction on a contact node, F U(s) with U' = (2/pi) atan(s / u0) [2.7]: the force F (friction
// factor m k A or Coulomb mu max(N, 0)), the slip s along the die, phi = U'(s) and the stiffness
// of F phi in s (secant phi / s for the direct iterations, else the tangent F dphi/ds).
struct NodeFriction {
  double force = 0.0, slip = 0.0, phi = 0.0, stiffness = 0.0;
  std::array<double, 2> tangent{};
};
NodeFriction node_friction(const Parameters& p, const DieGeometry& dies, int die, double k,
                           double area, double normal_force, Vec2 velocity, bool secant);

}  // namespace mushy::fem::capsule::internal
