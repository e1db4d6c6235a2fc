#pragma once
// Remeshing of the capsule from its deformed boundary with the gmsh mesher (an external
// executable, so the build needs no gmsh library): the boundary loop's nodes are kept exactly
// (each boundary edge stays one mesh edge), the inside is meshed anew with quadrilaterals
// (Frontal-Delaunay triangles recombined by Blossom, which gives all quads when the number of
// boundary edges is even). Keeping the boundary nodes keeps the capsule's and the cavity's
// volumes exactly and lets die contact and the interface chain carry over node by node. When
// Blossom cannot make all quads (coarse, thin walls), the fall-back splits every element, which
// puts a node on each boundary edge's midpoint (straight edges: the volumes are still exact).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "support/vec2.h"

namespace mushy::fem::capsule {

struct RemeshRequest {
  std::vector<Vec2> boundary;      // one closed loop, counter-clockwise, no repeated first node
  double element_size = 0.0;       // target size inside (m)
  std::string mesher = "gmsh";     // executable, looked up on PATH when it has no '/'
  std::filesystem::path work_dir;  // where the .geo/.msh/.log go (created; kept on failure)
  // When Blossom leaves triangles on every try, mesh at twice the size and split every element
  // into quads; each boundary edge then gets a midpoint node.
  bool allow_edge_midpoints = true;
};

struct RemeshResult {
  std::vector<Vec2> vertices;  // boundary[k] is vertices[k]; new inner nodes follow
  // Quadrilaterals in deal.II's vertex order (0,0) (1,0) (0,1) (1,1), positively oriented.
  std::vector<std::array<unsigned, 4>> cells;
  std::string algorithm;     // which gmsh algorithm produced it
  double size_factor = 1.0;  // inner size used, as a fraction of element_size
  // Per boundary edge k (boundary[k] to boundary[k+1]): the vertex added at its midpoint by the
  // subdivision fall-back, or -1 (always -1 without it).
  std::vector<int> edge_midpoint;
};

// Throws std::runtime_error naming the mesher's failure (and where its log is) when no
// all-quadrilateral mesh could be made. The boundary must have an even number of edges.
RemeshResult remesh_with_gmsh(const RemeshRequest& request);

}  // namespace mushy::fem::capsule
