#pragma once
// Transfer of a quadrature-point field (the effective strain) and of nodal values (velocities)
// from one quadrilateral mesh to another covering the same region, for remeshing. Plain C++ (no
// deal.II): the meshes are vertex lists with cells in deal.II's vertex order (0,0) (1,0) (0,1)
// (1,1) and the quadrature is deal.II's 2 x 2 Gauss rule (x fastest).
//
// Method: each old cell's bilinear Gauss-point field is extrapolated to its corners and averaged
// at the nodes (area-weighted), then interpolated bilinearly at the new points (Hinton-Campbell
// smoothing; the usual choice in metal-forming remeshing). Exact for a linear field on affine
// cells. Nodal values are floored (the strain at 0): extrapolation can undershoot near a spike.
#include <array>
#include <limits>
#include <vector>

#include "support/vec2.h"

namespace mushy::fem::capsule {

struct QuadMesh {
  std::vector<Vec2> vertices;
  std::vector<std::array<unsigned, 4>> cells;
};

// x(ξ, η) of cell c, (ξ, η) in [0, 1]^2.
Vec2 map_to_real(const QuadMesh& mesh, unsigned c, double xi, double eta);

// Nodal values from values at each cell's 4 Gauss points (cells.size() * 4 entries), at least
// `floor`.
std::vector<double> gauss_to_nodes(const QuadMesh& mesh, const std::vector<double>& gauss,
                                   double floor = -std::numeric_limits<double>::infinity());

// Finds the cell containing a point and the point's unit coordinates; a point outside every
// cell (round-off at the boundary) goes to the nearest cell, unit coordinates clamped.
class PointLocator {
 public:
  explicit PointLocator(const QuadMesh& mesh);
  struct Hit {
    unsigned cell = 0;
    double xi = 0.0, eta = 0.0;
    bool inside = false;
  };
  Hit locate(Vec2 p) const;

 private:
  const QuadMesh& mesh_;
  Vec2 lo_, cell_size_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<unsigned>> buckets_;
};

// The nodal field interpolated at the points (bilinear in the cell that holds each point).
std::vector<double> interpolate(const QuadMesh& mesh, const PointLocator& locator,
                                const std::vector<double>& nodal, const std::vector<Vec2>& points);

}  // namespace mushy::fem::capsule
