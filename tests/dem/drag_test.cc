// Oseen drag [2.6] and its guard past the Reynolds limit; drag relative to the liquid that
// moves with the cavity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "dem_service/liquid/oseen_drag.h"
#include "engine_fixture.h"

namespace mushy::dem {
namespace {

const OseenDrag kDrag{8e-3, 6900.0, 1.0, 1e-3};     // thesis liquid, 1 mm slice
constexpr double kMajor = 3.2e-4, kWidth = 6.4e-4;  // a disc-like width: L3 = 2αr

TEST(OseenDrag, MatchesLambsFormulaAtSmallReynoldsNumber) {
  const double v = 1e-3;  // Re = αr ρ v / η ≈ 2.8e-4
  std::uint64_t hits = 0;
  const Vec2 f = kDrag.force({v, 0}, kMajor, kWidth, &hits);
  const double re = kMajor * 6900.0 * v / 8e-3;
  const double expected =
      4 * std::numbers::pi * 8e-3 * v / (std::log(4 / re) - OseenDrag::kEuler + 0.5) * 1e-3;
  EXPECT_NEAR(f.x, -expected, 1e-12 * expected);
  EXPECT_DOUBLE_EQ(f.y, 0.0);
  EXPECT_EQ(hits, 0u);
}

TEST(OseenDrag, ScalesWithTheProjectedLength) {
  std::uint64_t hits = 0;
  const Vec2 full = kDrag.force({0, 1e-3}, kMajor, kWidth, &hits);
  const Vec2 half = kDrag.force({0, 1e-3}, kMajor, kWidth / 2, &hits);
  EXPECT_NEAR(half.y, full.y / 2, 1e-15);
}

TEST(OseenDrag, GuardKeepsTheForceFiniteOpposedAndContinuousAtHighSpeed) {
  const double v_limit = 1.0 * 8e-3 / (kMajor * 6900.0);  // Re = limit
  std::uint64_t hits = 0;
  double last = 0.0;
  // Up through the limit and far beyond the singular Re ≈ 3.70 (v = 10 m/s: Re ≈ 2760).
  for (double v = 1e-6; v < 1e2; v *= 1.05) {
    const Vec2 f = kDrag.force({v, -v}, kMajor, kWidth, &hits);
    ASSERT_TRUE(std::isfinite(f.x) && std::isfinite(f.y)) << "v = " << v;
    ASSERT_LT(f.x, 0.0) << "drag must oppose the motion at v = " << v;
    ASSERT_GT(f.y, 0.0);
    const double mag = norm(f);
    ASSERT_GT(mag, last) << "drag must grow with speed at v = " << v;
    last = mag;
  }
  EXPECT_GT(hits, 0u);
  // Continuous across the limit.
  const double below = norm(kDrag.force({v_limit * (1 - 1e-9), 0}, kMajor, kWidth, nullptr));
  const double above = norm(kDrag.force({v_limit * (1 + 1e-9), 0}, kMajor, kWidth, nullptr));
  EXPECT_NEAR(above / below, 1.0, 1e-6);
}

// The bound the critical step takes (engine2d/engine.cc): no speed or width gives more drag per
// unit speed, and the widest grain past the Reynolds limit reaches it.
TEST(OseenDrag, MaxCoefficientBoundsTheDragPerUnitSpeedAndIsReached) {
  const double c = kDrag.max_coefficient();
  ASSERT_GT(c, 0.0);
  for (double v = 1e-9; v < 1e3; v *= 1.3)
    for (const double width : {kWidth, kWidth / 3})
      ASSERT_LE(norm(kDrag.force({v, 0}, kMajor, width, nullptr)) / v, c * (1 + 1e-12))
          << "v = " << v;
  EXPECT_NEAR(norm(kDrag.force({10.0, 0}, kMajor, kWidth, nullptr)) / 10.0, c, 1e-12 * c);
  EXPECT_EQ((OseenDrag{0.0, 6900.0, 1.0, 1e-3}.max_coefficient()), 0.0);
}

TEST(OseenDrag, ZeroOrVanishingSpeedGivesNoForceAndNoNaN) {
  const Vec2 zero = kDrag.force({0, 0}, kMajor, kWidth, nullptr);
  EXPECT_EQ(zero.x, 0.0);
  const double tiny = std::numeric_limits<double>::denorm_min();
  const Vec2 f = kDrag.force({tiny, 0}, kMajor, kWidth, nullptr);
  EXPECT_TRUE(std::isfinite(f.x));
  EXPECT_LE(f.x, 0.0);
}

TEST(OseenDrag, SingularReynoldsNumberIsWhereTheDenominatorVanishes) {
  const double re = OseenDrag::singular_reynolds();
  EXPECT_NEAR(std::log(4 / re) - OseenDrag::kEuler + 0.5, 0.0, 1e-14);
  EXPECT_NEAR(re, 3.7, 0.01);
}

}  // namespace
}  // namespace mushy::dem

namespace mushy::dem {
namespace {

// The liquid moves with the cavity (issue 13, defect 2): a contact-free grain at rest in a cavity
// that is upset affinely (x stretched by 5/4, y shortened by 4/5) is taken up by the flow within
// its drag relaxation time τ (≈ 1.6 % of the motion: m / c with c = 4πη/(ln(4/Re) − E + ½) ×
// L3/2αr × thickness [2.6]) and ends at the affine image of where it started, lagging by about
// τ/T. Against a liquid at rest it does not move at all.
TEST(CavityFlowDrag, AContactFreeGrainMovesWithTheAffinelyDeformingCavity) {
  for (const bool follows : {true, false}) {
    EngineParams p = testing::thesis_params();
    p.count = 1;
    p.liquid = LiquidKind::kDrag;
    p.liquid_follows_cavity = follows;
    p.liquid_viscosity = 5.0;          // Pa s: Re ≈ 0.04 at the flow's 0.1 m/s, τ ≈ 1.6e-4 s
    p.laws = {100.0, 30.0, 0.0, 0.0};  // soft walls: the step resolves the drag's τ
    p.mass_scaling = 1.0;              // m ≈ 1.1e-6 kg
    Engine e(p);
    const auto cavity = testing::box(10e-3, 10e-3);
    const double duration = 1e-2;
    const Vec2 start{2e-3, 7e-3};
    e.place(testing::grains({{start, 0.3, 3e-4, 1.5e-4}}), cavity);
    std::vector<Vec2> target;
    for (Vec2 n : cavity) target.push_back({1.25 * n.x, 0.8 * n.y});
    e.advance(target, duration);
    const Vec2 end{e.particles().x[0], e.particles().y[0]};
    const Vec2 affine{1.25 * start.x, 0.8 * start.y};
    const double error = norm(end - affine) / norm(affine - start);
    std::printf("[ measured ] grain, liquid %s: off the affine image by %.4f of its path\n",
                follows ? "with the cavity" : "at rest", error);
    if (follows)
      EXPECT_LT(error, 0.05) << "end (" << end.x << ", " << end.y << ")";
    else
      EXPECT_GT(error, 0.99) << "end (" << end.x << ", " << end.y << ")";
  }
}

}  // namespace
}  // namespace mushy::dem

namespace mushy::dem {
namespace {

// A billet's liquid moves with its liquid cells (liquid.flow = cells): a packed billet of discs
// set moving rigidly sees, at every grain inside the liquid, a liquid moving with it, so the
// cells' drag [5.5] acts on a zero relative velocity; at rest (the C++ default) nothing is
// computed and the drag is the thesis's.
TEST(CellFlowDrag, ARigidlyMovingBilletSeesItsLiquidMovingWithIt) {
  EngineParams p = testing::thesis_params();
  p.scene = SceneKind::kBillet;
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.count = 30;
  p.solid_fraction = 0.65;
  p.safety = 0.3;
  p.liquid = LiquidKind::kCells;
  p.packing_stages = 4;
  p.liquid_follows_cells = true;
  Engine e(p);
  e.pack(testing::box(2e-3, 2e-3));
  const Vec2 V{0.003, -0.002};
  Particles& g = e.particles();
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] = V.x, g.vy[i] = V.y;
  e.run(1);
  const auto& u = e.cell_liquid_velocity();
  ASSERT_EQ(u.size(), g.size());
  ASSERT_NE(e.liquid_cells(), nullptr);
  const auto& mesh = e.liquid_cells()->cells();
  std::vector<int> cells_on(g.size(), 0);
  for (std::size_t c = 0; c < mesh.size(); ++c)
    if (liquid::is_active(mesh.status[c]))
      for (int k : mesh.vertices[c]) ++cells_on[k];
  std::size_t checked = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (cells_on[i] < 2) continue;
    EXPECT_LT(norm(u[i] - V), 1e-12 * norm(V)) << "grain " << i;
    ++checked;
  }
  EXPECT_GT(checked, g.size() / 2);

  p.liquid_follows_cells = false;
  Engine rest(p);
  rest.pack(testing::box(2e-3, 2e-3));
  rest.run(1);
  EXPECT_TRUE(rest.cell_liquid_velocity().empty());
}

}  // namespace
}  // namespace mushy::dem
