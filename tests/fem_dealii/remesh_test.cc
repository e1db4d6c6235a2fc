// Remeshing of the capsule: the field transfer against exact answers, the gmsh remesher's
// contract (boundary kept, all quadrilaterals), and 50 % strokes with concave and convex dies
// that need remeshing to finish, with volumes held across every transfer.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "fem_service/backends/dealii/capsule_solver.h"
#include "fem_service/backends/dealii/field_transfer.h"
#include "fem_service/backends/dealii/remesher.h"

namespace mushy::fem::capsule {
namespace {

// An nx x ny structured mesh of [0, w] x [0, h] with interior nodes jiggled by `jiggle` of a cell.
QuadMesh grid(int nx, int ny, double w, double h, double jiggle, unsigned seed) {
  QuadMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jiggle, jiggle);
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      Vec2 p{w * i / nx, h * j / ny};
      if (i > 0 && i < nx && j > 0 && j < ny) p = p + Vec2{u(rng) * w / nx, u(rng) * h / ny};
      m.vertices.push_back(p);
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto at = [&](int a, int b) { return static_cast<unsigned>(b * (nx + 1) + a); };
      m.cells.push_back({at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)});
    }
  return m;
}

std::vector<Vec2> gauss_points(const QuadMesh& m) {
  const double g0 = 0.5 - 0.5 / std::sqrt(3.0), g1 = 0.5 + 0.5 / std::sqrt(3.0);
  std::vector<Vec2> out;
  for (unsigned c = 0; c < m.cells.size(); ++c)
    for (const auto& [xi, eta] : {std::pair{g0, g0}, {g1, g0}, {g0, g1}, {g1, g1}})
      out.push_back(map_to_real(m, c, xi, eta));
  return out;
}

// A linear field is reproduced exactly: Gauss values -> nodes -> points of another mesh.
TEST(FieldTransfer, ReproducesALinearFieldExactly) {
  const auto f = [](Vec2 p) { return 1.0 + 3.0 * p.x - 2.0 * p.y; };
  const QuadMesh from = grid(7, 5, 2.0, 1.0, 0.3, 1), to = grid(11, 9, 2.0, 1.0, 0.35, 2);
  std::vector<double> g;
  for (const Vec2 p : gauss_points(from)) g.push_back(f(p));
  const auto nodal = gauss_to_nodes(from, g);
  // On a distorted mesh the Gauss extrapolation is only approximately linear; on an affine mesh
  // (below) the whole chain is exact.
  const PointLocator loc(from);
  const auto out = interpolate(from, loc, nodal, gauss_points(to));
  const auto qp = gauss_points(to);
  double worst = 0.0;
  for (std::size_t k = 0; k < qp.size(); ++k) worst = std::max(worst, std::abs(out[k] - f(qp[k])));
  std::printf("linear field through jiggled meshes: worst error %.2e (range 1..7)\n", worst);
  EXPECT_LT(worst, 1e-12);  // a linear field is bilinear in (xi, eta) on any quadrilateral
  const QuadMesh affine = grid(7, 5, 2.0, 1.0, 0.0, 3);
  g.clear();
  for (const Vec2 p : gauss_points(affine)) g.push_back(f(p));
  const PointLocator la(affine);
  const auto exact = interpolate(affine, la, gauss_to_nodes(affine, g), qp);
  for (std::size_t k = 0; k < qp.size(); ++k) EXPECT_NEAR(exact[k], f(qp[k]), 1e-12);
}

TEST(FieldTransfer, StaysAboveItsFloorAndLocatesEveryPoint) {
  const QuadMesh from = grid(6, 6, 1.0, 1.0, 0.3, 4);
  std::vector<double> g(from.cells.size() * 4, 0.0);
  g[4 * 17 + 2] = 1.0;  // a spike: extrapolation would overshoot and undershoot
  const auto nodal = gauss_to_nodes(from, g, 0.0);
  double top = 0.0;
  for (const double v : nodal) {
    EXPECT_GE(v, 0.0);
    top = std::max(top, v);
  }
  EXPECT_GT(top, 0.0);
  EXPECT_LT(top, 2.0);  // the corner extrapolation of one spike (1 + sqrt3 / 2 at most)
  const PointLocator loc(from);
  const QuadMesh to = grid(9, 8, 1.0, 1.0, 0.3, 5);
  for (const Vec2 p : to.vertices) {
    const auto hit = loc.locate(p);
    EXPECT_NEAR(norm(map_to_real(from, hit.cell, hit.xi, hit.eta) - p), 0.0, 1e-12);
  }
}

double loop_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) a += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * a;
}

// The remesher keeps the boundary nodes as they are and fills the inside with positive quads.
TEST(Remesher, KeepsTheBoundaryAndMakesPositiveQuadrilaterals) {
  std::vector<Vec2> b;
  const int n = 40;  // a bulged square, even edge count
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    const double r = 5e-3 * (1.0 + 0.15 * std::cos(4 * t));
    b.push_back({r * std::cos(t), r * std::sin(t)});
  }
  RemeshRequest rq;
  rq.boundary = b;
  rq.element_size = 1e-3;
  rq.work_dir = std::filesystem::temp_directory_path() / "mushy-remesh-test";
  const RemeshResult m = remesh_with_gmsh(rq);
  ASSERT_GE(m.vertices.size(), b.size());
  for (std::size_t k = 0; k < b.size(); ++k) EXPECT_EQ(m.vertices[k].x, b[k].x);
  double area = 0.0;
  for (const auto& c : m.cells) {
    const Vec2 p0 = m.vertices[c[0]], p1 = m.vertices[c[1]], p2 = m.vertices[c[2]],
               p3 = m.vertices[c[3]];
    const double a = 0.5 * cross(p3 - p0, p2 - p1);  // deal.II order: (0,0) (1,0) (0,1) (1,1)
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area / loop_area(b), 1.0, 1e-12);
  std::printf("remesher: %zu boundary nodes -> %zu cells by %s\n", b.size(), m.cells.size(),
              m.algorithm.c_str());
  rq.boundary.pop_back();
  EXPECT_THROW(remesh_with_gmsh(rq), std::invalid_argument);  // odd edge count
  rq.boundary = b;
  rq.mesher = "no-such-mesher-here";
  try {
    remesh_with_gmsh(rq);
    ADD_FAILURE() << "a missing mesher must be an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gmsh"), std::string::npos) << e.what();
  }
}

// The default capsule, element size in m, die angle in degrees, steps of 2 %.
Parameters capsule(double element, double die_angle_deg = 0.0) {
  Parameters p;
  p.mesh.element_size = element;
  p.newton.max_reduction_step = 0.02;
  p.dies.angle = die_angle_deg * std::numbers::pi / 180.0;
  return p;
}

// The default capsule upset to 50 % by inclined dies: it needs remeshing, keeps the magnet's
// volume, the capsule's volume across each remesh, and the power balance after them.
void upset_with_dies(double angle_deg) {
  Parameters p = capsule(1e-3, angle_deg);
  p.remesh.quality = 0.55;  // above what the stroke reaches without remeshing (0.42-0.47)
  CapsuleSolver s(p);
  const double v0 = s.magnet_volume();
  const std::size_t interface_nodes = s.interface_polygon().size();
  double worst_volume = 0.0, worst_balance = 0.0, worst_remesh = 0.0;
  unsigned remeshes = 0;
  for (int k = 1; k <= 25; ++k) {
    const auto rep = s.advance_to(0.02 * k);
    remeshes += rep.remeshes;
    worst_remesh = std::max(worst_remesh, rep.remesh_volume_change);
    worst_volume = std::max(worst_volume, std::abs(s.magnet_volume() / v0 - 1.0));
    const double sum = rep.plastic_power + rep.friction_power + rep.magnet_power;
    worst_balance = std::max(worst_balance, std::abs(sum / rep.die_power - 1.0));
  }
  std::printf(
      "die angle %+.0f deg to 50 %%: %u remeshes, final quality %.3f, min angle %.1f deg, magnet "
      "volume drift %.1e, worst remesh volume change %.1e, worst power balance %.1e, last strain "
      "transfer %+.2e\n",
      angle_deg, remeshes, s.mesh_quality(), s.min_corner_angle() * 180 / std::numbers::pi,
      worst_volume, worst_remesh, worst_balance, s.last_strain_transfer());
  EXPECT_NEAR(s.reduction(), 0.5, 1e-12);
  EXPECT_EQ(remeshes, s.remeshes());
  EXPECT_GE(remeshes, 1u);
  EXPECT_EQ(s.interface_polygon().size(), interface_nodes);  // the DEM's wall keeps its nodes
  EXPECT_LT(worst_volume, 1e-4);
  EXPECT_LT(worst_remesh, 1e-9);
  EXPECT_LT(worst_balance, 0.005);
  EXPECT_GT(s.mesh_quality(), p.mesh.min_quality);
}

// A remesh in the middle of a stroke barely changes what follows: the load and the magnet
// pressure 14 % of reduction later against a run without it; save/restore undo a remesh.
TEST(CapsuleRemeshing, AForcedRemeshLeavesTheSolutionAlmostUnchanged) {
  const Parameters p = capsule(0.5e-3);
  CapsuleSolver a(p), b(p);
  a.advance_to(0.16);
  b.advance_to(0.16);
  const auto before = b.save();
  const std::size_t cells = b.n_cells();
  const double strain = b.strain_integral();
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_LT(b.remesh(), 1e-12);
  const double remesh_ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double transfer = b.strain_integral() / strain - 1.0;
  EXPECT_NE(b.n_cells(), cells);
  EXPECT_EQ(b.remeshes(), 1u);
  const auto ra = a.advance_to(0.30), rb = b.advance_to(0.30);
  std::printf(
      "forced remesh at 16 %%: %zu -> %zu cells in %.0f ms (gmsh + transfer), strain integral "
      "%+.2e; at 30 %% load %+.2e, "
      "magnet pressure %+.2e relative to no remesh\n",
      cells, b.n_cells(), remesh_ms, transfer, rb.die_load / ra.die_load - 1,
      rb.magnet_pressure / ra.magnet_pressure - 1);
  EXPECT_LT(std::abs(transfer), 0.01);
  EXPECT_NEAR(rb.die_load / ra.die_load, 1.0, 0.015);
  EXPECT_NEAR(rb.magnet_pressure / ra.magnet_pressure, 1.0, 0.015);
  b.restore(*before);
  EXPECT_EQ(b.n_cells(), cells);
  EXPECT_EQ(b.remeshes(), 0u);
  EXPECT_DOUBLE_EQ(b.reduction(), 0.16);
  const auto again = b.advance_to(0.30);
  EXPECT_NEAR(again.die_load / ra.die_load, 1.0, 1e-9);
}

TEST(CapsuleRemeshing, ConcaveDiesReachHalfReduction) {
  upset_with_dies(5.0);
}

// With a strict quality floor the concave stroke stops with the mesh-quality message unless it
// may remesh; remeshing on a higher threshold takes it to 50 %.
TEST(CapsuleRemeshing, RemeshingIsWhatLetsAStrictQualityFloorFinish) {
  Parameters p = capsule(1e-3, 5.0);
  p.mesh.min_quality = 0.45;
  p.remesh.quality = 0.6;
  p.remesh.max_remeshes = 0;
  {
    CapsuleSolver s(p);
    try {
      s.advance_to(0.5);
      ADD_FAILURE() << "expected the quality floor to stop the run";
    } catch (const std::runtime_error& e) {
      std::printf("without remeshing: stopped at %.0f %%: %s\n", 100 * s.reduction(), e.what());
      EXPECT_NE(std::string(e.what()).find("fem.min_mesh_quality"), std::string::npos);
      EXPECT_LT(s.reduction(), 0.5);
    }
  }
  p.remesh.max_remeshes = 20;
  CapsuleSolver s(p);
  s.advance_to(0.5);
  std::printf("with remeshing: 50 %% after %u remeshes, quality %.3f\n", s.remeshes(),
              s.mesh_quality());
  EXPECT_GE(s.remeshes(), 1u);
  EXPECT_GT(s.mesh_quality(), 0.45);
}

TEST(CapsuleRemeshing, ConvexDiesReachHalfReduction) {
  upset_with_dies(-2.0);
}

}  // namespace
}  // namespace mushy::fem::capsule
