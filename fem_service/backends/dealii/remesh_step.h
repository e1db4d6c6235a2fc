#pragma once
// The capsule's remeshing step on plain node data (no deal.II): the boundary as one loop, a new
// mesh inside it (remesher.h), and the nodes' roles (axis, cavity wall, reported to the DEM, die
// contact) and the cavity chain carried over to the new mesh's numbering. The solver then
// rebuilds its finite element space on the result and transfers the fields (field_transfer.h).
#include <array>
#include <string>
#include <vector>

#include "support/vec2.h"

namespace mushy::fem::capsule::internal {

// What each node is, per node; the cavity wall as a chain of nodes (counter-clockwise, from the
// axis to the axis).
struct NodeRoles {
  std::vector<char> on_axis, on_interface;
  std::vector<char> reported;  // interface nodes given to the DEM (not remeshing's midpoints)
  std::vector<int> contact;    // die_contact.h's kNoDie, kLowerDie, kUpperDie
  std::vector<unsigned> chain;
};

// The boundary's vertices as one closed loop, counter-clockwise (the body on the left), from the
// boundary edges (in the mesh's face order) of the mesh whose vertices are at x.
std::vector<unsigned> boundary_loop(const std::vector<std::array<unsigned, 2>>& boundary_edges,
                                    const std::vector<Vec2>& x);

struct RemeshedMesh {
  std::vector<Vec2> vertices;
  std::vector<std::array<unsigned, 4>> cells;  // deal.II vertex order
  NodeRoles roles;
  std::vector<int> from;  // old index of each new node that is an old boundary node, else -1
};

// A new mesh inside the boundary loop of the mesh at x (gmsh, remesher.h): boundary nodes keep
// their positions and roles; a node added on a boundary edge takes what both ends share and is
// never reported. An odd loop first gets the longest edge off the cavity wall split.
RemeshedMesh remesh_inside_boundary(const std::vector<Vec2>& x, const std::vector<unsigned>& loop,
                                    const NodeRoles& roles, double element_size,
                                    const std::string& mesher);

}  // namespace mushy::fem::capsule::internal
