#pragma once
// The capsule's initial mesh as plain data (no deal.II): a structured grid of the right half
// with grid lines at the cavity's edges and the cells inside the cavity left out.
#include <array>
#include <vector>

#include "fem_service/backends/dealii/parameters.h"
#include "support/vec2.h"

namespace mushy::fem::capsule::internal {

// The plain description of a mesh: what a snapshot stores and what a triangulation is built from.
struct MeshTopology {
  std::vector<Vec2> vertices;
  std::vector<std::array<unsigned, 4>> cells;  // deal.II vertex order: (0,0) (1,0) (0,1) (1,1)
  bool operator==(const MeshTopology& o) const { return cells == o.cells; }
};

struct InitialMesh {
  MeshTopology mesh;
  std::vector<char> on_axis, on_interface;  // per vertex
  std::vector<unsigned> chain;  // cavity wall, counter-clockwise (bottom, side, top); empty: none
};

// The fewest elements across the capsule's wall (side wall and lids) of the initial mesh;
// elsewhere the cells are element_size. At zeta = 20 % the thesis's wall is ~0.5 mm, one
// element of the default 0.5 mm without this floor.
inline constexpr int kMinWallElements = 2;

InitialMesh make_initial_mesh(const Geometry& g, double element_size);

}  // namespace mushy::fem::capsule::internal
