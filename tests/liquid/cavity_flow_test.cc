// The liquid's velocity in a sealed cavity (dem_service/liquid/cavity_flow.h): mean-value
// interpolation of the wall's velocities reproduces any affine motion, in a convex and a
// non-convex cavity, in the plane and in the meridian half-plane, and gives the wall's own
// velocity on the wall.
#include "dem_service/liquid/cavity_flow.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace mushy::dem::liquid {
namespace {

struct Affine {
  Vec2 u0;
  double a, b, c, d;  // u = u0 + [a b; c d] x
  Vec2 operator()(Vec2 x) const { return {u0.x + a * x.x + b * x.y, u0.y + c * x.x + d * x.y}; }
};

std::vector<Vec2> velocities(const std::vector<Vec2>& nodes, const Affine& f) {
  std::vector<Vec2> v;
  for (Vec2 p : nodes) v.push_back(f(p));
  return v;
}

// A barrelled capsule's cavity (convex) and an L-shaped one (non-convex), counter-clockwise.
std::vector<Vec2> barrel() {
  std::vector<Vec2> p;
  for (int k = 0; k < 40; ++k) {
    const double t = 2.0 * M_PI * k / 40;
    p.push_back({5e-3 * std::cos(t) * (1.0 + 0.1 * std::cos(2 * t)), 4e-3 * std::sin(t)});
  }
  return p;
}
std::vector<Vec2> ell() {
  return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
}

bool inside(const std::vector<Vec2>& poly, Vec2 x) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    if ((poly[i].y > x.y) != (poly[j].y > x.y) &&
        x.x < (poly[j].x - poly[i].x) * (x.y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

void expect_affine_reproduced(const std::vector<Vec2>& poly, double size) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Affine f{{u(rng), u(rng)}, u(rng) / size, u(rng) / size, u(rng) / size, u(rng) / size};
  const auto vel = velocities(poly, f);
  Vec2 lo = poly[0], hi = poly[0];
  for (Vec2 p : poly)
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)},
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  std::uniform_real_distribution<double> ux(lo.x, hi.x), uy(lo.y, hi.y);
  int tested = 0;
  while (tested < 500) {
    const Vec2 x{ux(rng), uy(rng)};
    if (!inside(poly, x)) continue;
    ++tested;
    const Vec2 got = mean_value_velocity(poly, vel, x), want = f(x);
    ASSERT_NEAR(got.x, want.x, 1e-10) << x.x << " " << x.y;
    ASSERT_NEAR(got.y, want.y, 1e-10) << x.x << " " << x.y;
  }
}

TEST(CavityFlow, AnAffineMotionIsReproducedInsideAConvexCavity) {
  expect_affine_reproduced(barrel(), 5e-3);
}

TEST(CavityFlow, AnAffineMotionIsReproducedInsideANonConvexCavity) {
  expect_affine_reproduced(ell(), 1.0);
}

TEST(CavityFlow, EitherOrientationGivesTheSameField) {
  auto p = barrel();
  const Affine f{{0.1, -0.2}, 3.0, 1.0, -2.0, 0.5};
  const auto v = velocities(p, f);
  std::vector<Vec2> rp(p.rbegin(), p.rend()), rv(v.rbegin(), v.rend());
  const Vec2 x{1e-3, -0.5e-3};
  const Vec2 a = mean_value_velocity(p, v, x), b = mean_value_velocity(rp, rv, x);
  EXPECT_NEAR(a.x, b.x, 1e-14);
  EXPECT_NEAR(a.y, b.y, 1e-14);
}

// On the wall the liquid moves with it (no slip): at a node its velocity, on an edge the
// linear interpolation of its two nodes', also for a velocity that is not affine.
TEST(CavityFlow, OnTheWallTheLiquidHasTheWallsVelocity) {
  const auto p = ell();
  const std::vector<Vec2> v{{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {2, 2}, {-3, 1}};
  const Vec2 at_node = mean_value_velocity(p, v, p[4]);
  EXPECT_EQ(at_node.x, 2.0);
  EXPECT_EQ(at_node.y, 2.0);
  const Vec2 on_edge = mean_value_velocity(p, v, {0.5, 0.0});  // a quarter along edge 0
  EXPECT_NEAR(on_edge.x, 0.75, 1e-12);
  EXPECT_NEAR(on_edge.y, 0.25, 1e-12);
  // Just inside, the field is continuous with the wall's.
  const Vec2 near = mean_value_velocity(p, v, {0.5, 1e-7});
  EXPECT_NEAR(near.x, 0.75, 1e-5);
  EXPECT_NEAR(near.y, 0.25, 1e-5);
}

// Upsetting of an axisymmetric cavity at strain rate e: u_ρ = e ρ / 2, u_z = −e (z − z0), the
// profile from the axis at the bottom to the axis at the top.
TEST(CavityFlow, AnAxisymmetricUpsettingIsReproducedInTheMeridianPlane) {
  const double e = 0.3, z0 = 1e-3;
  std::vector<Vec2> profile{{0, 0}};
  for (int k = 0; k <= 10; ++k)
    profile.push_back({4e-3 + 0.3e-3 * std::sin(M_PI * k / 10), 6e-3 * k / 10});
  profile.push_back({0, 6e-3});
  std::vector<Vec2> v;
  for (Vec2 n : profile) v.push_back({0.5 * e * n.x, -e * (n.y - z0)});
  for (Vec2 x : {Vec2{1e-3, 3e-3}, Vec2{0.0, 2e-3}, Vec2{3.9e-3, 0.5e-3}, Vec2{2e-3, 5.9e-3}}) {
    const Vec2 u = meridian_mean_value_velocity(profile, v, x);
    EXPECT_NEAR(u.x, 0.5 * e * x.x, 1e-12) << x.x << " " << x.y;
    EXPECT_NEAR(u.y, -e * (x.y - z0), 1e-12) << x.x << " " << x.y;
  }
}

}  // namespace
}  // namespace mushy::dem::liquid

namespace mushy::dem::liquid {
namespace {

// The split loops (packed arithmetic) give the plain loop's result bit for bit: inside, near and
// on the wall, on nodes and edges, in a convex and a non-convex cavity, either orientation.
TEST(CavityFlow, TheFastLoopsEqualThePlainLoopBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::size_t points = 0;
  for (std::vector<Vec2> poly : {barrel(), ell()}) {
    for (int flip = 0; flip < 2; ++flip) {
      if (flip) std::reverse(poly.begin(), poly.end());
      std::vector<Vec2> v;
      for (std::size_t k = 0; k < poly.size(); ++k) v.push_back({unit(rng), unit(rng)});
      std::vector<Vec2> xs = poly;                   // on the nodes
      for (std::size_t k = 0; k < poly.size(); ++k)  // on the edges' midpoints
        xs.push_back((poly[k] + poly[(k + 1) % poly.size()]) * 0.5);
      double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
      for (Vec2 p : poly) {
        lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
        lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
      }
      for (int k = 0; k < 2000; ++k)
        xs.push_back({lo_x + (hi_x - lo_x) * 0.5 * (1 + unit(rng)),
                      lo_y + (hi_y - lo_y) * 0.5 * (1 + unit(rng))});
      for (Vec2 x : xs) {
        const Vec2 fast = mean_value_velocity(poly, v, x);
        const Vec2 plain = mean_value_velocity_reference(poly, v, x);
        if (std::isnan(plain.x)) {
          EXPECT_TRUE(std::isnan(fast.x));
          continue;
        }
        ASSERT_EQ(fast.x, plain.x) << "at (" << x.x << ", " << x.y << ")";
        ASSERT_EQ(fast.y, plain.y) << "at (" << x.x << ", " << x.y << ")";
        ++points;
      }
    }
  }
  EXPECT_GT(points, 8000u);
}

}  // namespace
}  // namespace mushy::dem::liquid
