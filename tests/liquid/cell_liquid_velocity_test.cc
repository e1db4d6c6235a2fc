// CellLiquidVelocity in 2D: the liquid's velocity at each grain from the motion of the liquid
// cells (issue 13, defect 2). Exact for an affine motion of the grains; independent of the grain's
// own velocity; a billet moving rigidly feels no drag relative to it, while a liquid at rest
// drags it.
#include "dem_service/liquid/cells/cell_liquid_velocity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/liquid/cells/liquid_cells_2d.h"
#include "tests/liquid/quiet_liquid.h"

namespace mushy::dem::liquid {
namespace {

// An n x n square lattice of spacing d, each centre moved by up to `amplitude` d at random.
std::vector<Vec2> jittered(int n, double d, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  std::vector<Vec2> x;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) x.push_back(Vec2{i + u(rng), j + u(rng)} * d);
  return x;
}

// v = v0 + G x.
struct Affine {
  Vec2 v0;
  double g[2][2];
  Vec2 operator()(Vec2 x) const {
    return v0 + Vec2{g[0][0] * x.x + g[0][1] * x.y, g[1][0] * x.x + g[1][1] * x.y};
  }
};

// The grains on at least `least` liquid (active) cells.
std::vector<bool> in_liquid(const CellMesh<Vec2, 3>& mesh, std::size_t n, int least = 1) {
  std::vector<int> count(n, 0);
  for (std::size_t c = 0; c < mesh.size(); ++c)
    if (is_active(mesh.status[c]))
      for (int g : mesh.vertices[c]) ++count[g];
  std::vector<bool> on(n);
  for (std::size_t g = 0; g < n; ++g) on[g] = count[g] >= least;
  return on;
}

struct Billet {
  std::vector<Vec2> x, v;
  std::vector<double> r;
  LiquidCells2D cells{quiet()};
  CellLiquidVelocity<Vec2, 3> flow;
  Billet(int n, double d, unsigned seed) : x(jittered(n, d, 0.2, seed)) {
    v.assign(x.size(), Vec2{});
    r.assign(x.size(), 0.3 * d);
  }
  const std::vector<Vec2>& liquid_velocity() {
    cells.update(x, r, v, 1e-6);
    return flow.compute(cells.cells(), x, v);
  }
};

TEST(CellLiquidVelocity2D, IsExactForAnAffineMotionOfTheGrains) {
  const double d = 1e-3;
  Billet b(9, d, 7);
  // A shear, a stretch and a spin: |G| d ~ 1e-4 m/s next to v0 ~ 1e-2 m/s.
  const Affine field{{0.01, -0.02}, {{0.3, -0.7}, {0.2, -0.4}}};
  for (std::size_t i = 0; i < b.x.size(); ++i) b.v[i] = field(b.x[i]);
  const auto& u = b.liquid_velocity();
  // On one triangle a grain has two neighbours, which fix no plane: it takes their mean (a
  // corner grain); on two or more the fit is exact.
  const auto on = in_liquid(b.cells.cells(), b.x.size(), 2);
  int checked = 0;
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    if (!on[i]) continue;
    const Vec2 want = field(b.x[i]);
    EXPECT_NEAR(u[i].x, want.x, 1e-14) << "grain " << i;
    EXPECT_NEAR(u[i].y, want.y, 1e-14) << "grain " << i;
    ++checked;
  }
  EXPECT_GT(checked, 70);  // the 81 grains less the few on dropped hull triangles only
}

TEST(CellLiquidVelocity2D, DoesNotDependOnTheGrainsOwnVelocity) {
  const double d = 1e-3;
  Billet b(7, d, 3);
  const Affine field{{0.0, 0.0}, {{0.5, 0.0}, {0.0, -0.5}}};  // upsetting at constant area
  for (std::size_t i = 0; i < b.x.size(); ++i) b.v[i] = field(b.x[i]);
  const int g = 3 * 7 + 3;  // an interior grain, moving against the flow
  b.v[g] = Vec2{0.02, 0.01};
  const Vec2 u = b.liquid_velocity()[g];
  const Vec2 want = field(b.x[g]);
  EXPECT_NEAR(u.x, want.x, 1e-15);
  EXPECT_NEAR(u.y, want.y, 1e-15);
  // So it is dragged towards the flow, not towards rest.
  const Vec2 relative = b.v[g] - u;
  const Vec2 f = drag_force_2d(b.cells.parameters(), b.r[g], relative, nullptr);
  EXPECT_LT(dot(f, relative), 0.0);
}

TEST(CellLiquidVelocity2D, ARigidTranslationFeelsNoDragRelativeToTheCells) {
  const double d = 1e-3;
  Billet b(8, d, 11);
  const Vec2 V{0.01, -0.004};
  for (auto& v : b.v) v = V;
  const auto& u = b.liquid_velocity();
  const auto on = in_liquid(b.cells.cells(), b.x.size());
  const LiquidParameters& lp = b.cells.parameters();
  for (std::size_t i = 0; i < b.x.size(); ++i) {
    if (!on[i]) continue;
    const Vec2 relative = drag_force_2d(lp, b.r[i], b.v[i] - u[i], nullptr);
    const Vec2 at_rest = drag_force_2d(lp, b.r[i], b.v[i], nullptr);
    EXPECT_LT(norm(relative), 1e-12 * norm(at_rest)) << "grain " << i;
    EXPECT_GT(norm(at_rest), 0.0);
  }
  // The cells' own [5.5] is the at-rest one: what liquid.flow = at-rest applies.
  const auto& loads = b.cells.loads();
  EXPECT_NEAR(norm(loads.drag_force[20]), norm(drag_force_2d(lp, b.r[20], V, nullptr)), 1e-18);
}

TEST(CellLiquidVelocity2D, AGrainOnNoLiquidCellIsInLiquidAtRest) {
  CellMesh<Vec2, 3> mesh;  // no cells at all
  const std::vector<Vec2> x = {{0, 0}, {1, 0}, {0, 1}}, v = {{1, 2}, {1, 2}, {1, 2}};
  CellLiquidVelocity<Vec2, 3> flow;
  for (const Vec2& u : flow.compute(mesh, x, v)) {
    EXPECT_EQ(u.x, 0.0);
    EXPECT_EQ(u.y, 0.0);
  }
}

}  // namespace
}  // namespace mushy::dem::liquid
