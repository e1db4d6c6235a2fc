// CellLiquidVelocity in 3D: the liquid's velocity at each sphere from the motion of the liquid
// tetrahedra (issue 13, defect 2). Exact for an affine motion of the grains; independent of the
// grain's own velocity; a rigid translation feels no drag relative to it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem_service/liquid/cells/cell_liquid_velocity.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "tests/liquid3d/cells_3d_fixtures.h"

namespace mushy::dem::liquid {
namespace {

using namespace test3d;

// v = v0 + G x.
struct Affine {
  Vec3 v0;
  Mat3 g;
  Vec3 operator()(Vec3 x) const { return v0 + g * x; }
};

std::vector<bool> in_liquid(const CellMesh<Vec3, 4>& mesh, std::size_t n) {
  std::vector<bool> on(n, false);
  for (std::size_t c = 0; c < mesh.size(); ++c)
    if (is_active(mesh.status[c]))
      for (int g : mesh.vertices[c]) on[g] = true;
  return on;
}

TEST(CellLiquidVelocity3D, IsExactForAnAffineMotionOfTheGrains) {
  const double d = 1e-3;
  Grains g = jittered_lattice(6, d, 0.3 * d, 0.2, 5);
  const Affine field{{0.01, -0.02, 0.005},
                     Mat3{{{0.3, -0.7, 0.1}, {0.2, -0.4, 0.6}, {-0.5, 0.1, 0.2}}}};
  for (std::size_t i = 0; i < g.x.size(); ++i) g.v[i] = field(g.x[i]);
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-6);
  CellLiquidVelocity<Vec3, 4> flow;
  const auto& u = flow.compute(cells.cells(), g.x, g.v);
  const auto on = in_liquid(cells.cells(), g.x.size());
  int checked = 0;
  for (std::size_t i = 0; i < g.x.size(); ++i) {
    if (!on[i]) continue;
    const Vec3 want = field(g.x[i]);
    EXPECT_NEAR(u[i].x, want.x, 1e-14) << "grain " << i;
    EXPECT_NEAR(u[i].y, want.y, 1e-14) << "grain " << i;
    EXPECT_NEAR(u[i].z, want.z, 1e-14) << "grain " << i;
    ++checked;
  }
  EXPECT_GT(checked, 150);  // of 216
}

TEST(CellLiquidVelocity3D, DoesNotDependOnTheGrainsOwnVelocityAndFollowsARigidTranslation) {
  const double d = 1e-3;
  Grains g = jittered_lattice(5, d, 0.3 * d, 0.15, 9);
  const Vec3 V{0.01, -0.004, 0.02};
  for (auto& v : g.v) v = V;
  const int k = (2 * 5 + 2) * 5 + 2;  // the middle grain, moving against the others
  g.v[k] = Vec3{-0.03, 0.0, 0.01};
  LiquidCells3D cells(quiet());
  cells.update(g.x, g.r, g.v, 1e-6);
  CellLiquidVelocity<Vec3, 4> flow;
  const auto& u = flow.compute(cells.cells(), g.x, g.v);
  const auto on = in_liquid(cells.cells(), g.x.size());
  const LiquidParameters& lp = cells.parameters();
  for (std::size_t i = 0; i < g.x.size(); ++i) {
    if (!on[i]) continue;
    const Vec3 at_rest = drag_force_3d(lp, g.r[i], g.v[i]);
    EXPECT_GT(norm(at_rest), 0.0);
    if (static_cast<int>(i) == k) {
      EXPECT_NEAR(norm(u[i] - V), 0.0, 1e-15);  // the liquid moves with its neighbours
      continue;
    }
    bool touches_k = false;
    for (std::size_t c = 0; c < cells.cells().size(); ++c)
      for (int a : cells.cells().vertices[c])
        for (int b : cells.cells().vertices[c]) touches_k |= a == k && b == static_cast<int>(i);
    if (touches_k) continue;  // its fit includes the odd grain
    const Vec3 relative = drag_force_3d(lp, g.r[i], g.v[i] - u[i]);
    EXPECT_LT(norm(relative), 1e-12 * norm(at_rest)) << "grain " << i;
  }
}

}  // namespace
}  // namespace mushy::dem::liquid
