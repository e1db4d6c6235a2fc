#pragma once
// A billet's liquid velocity at each grain, from the motion of its liquid cells (issue 13,
// defect 2: the drag acts on the grain's velocity relative to the liquid, not to a liquid at
// rest). A cell's vertices are grains, so the cell moves with them; its liquid's velocity is the
// linear interpolation of its vertex grains' velocities. At grain g the liquid's velocity is the
// affine field u(x) = u_g + G (x − x_g) fitted by least squares to the velocities of g's
// neighbours (the other vertices of the active cells around g), each weighted by the size of
// every such cell it shares with g; u_g is returned. The grain's own velocity is left out: each
// cell's interpolant equals it at x_g, which would make every drag zero.
//
// Exact (to round-off) for any affine motion of the neighbours, v_j = v0 + G x_j, rigid motion
// included, so a grain moving with the packing feels no drag. It is the cells' kinematics, not a
// Stokes solution: between grains the liquid of a real billet is not linear, and a grain that
// moves against all its neighbours is dragged as by a liquid moving with them. Fallbacks: a grain
// whose neighbours do not span the plane / space (fewer than N, or collinear / coplanar) gets the
// weighted mean of their velocities (exact for translation); a grain on no active cell (outside
// the liquid) gets zero, the liquid at rest as before.
#include <span>
#include <vector>

#include "dem_service/liquid/cells/cell_pressure.h"

namespace mushy::dem::liquid {

template <class Vec, int N>
class CellLiquidVelocity {
 public:
  // The liquid velocity at every grain for the cells `mesh` (its status and sizes) and the grains'
  // current centres and velocities (one per grain, the mesh's vertex indices into them).
  const std::vector<Vec>& compute(const CellMesh<Vec, N>& mesh, std::span<const Vec> centres,
                                  std::span<const Vec> velocities);
  const std::vector<Vec>& velocity() const { return u_; }

 private:
  static constexpr int kD = N - 1;  // the dimension
  static constexpr int kM = N;      // unknowns per component: u_g and the kD columns of G
  // Per grain: the normal equations' matrix (kM x kM) and right-hand sides (kM x kD), the
  // weights' sum and the weighted sums of the neighbours' velocities and squared distances.
  struct Sums {
    double a[kM][kM];
    double b[kM][kD];
    double weight;
    double dist2;
  };
  std::vector<Sums> sums_;
  std::vector<Vec> u_;
};

}  // namespace mushy::dem::liquid
