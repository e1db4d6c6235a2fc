// Plane strain: a slice twice as thick has twice the mass, drag, wall area and contact springs
// (engine_params.h kStiffnessThickness), so every kinematic result is the same and every force
// doubles. The real engine, packed and compressed, once with t and once with 2t.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dem_service/liquid/cells/liquid_cells_2d.h"
#include "engine_fixture.h"

namespace mushy::dem {
namespace {

using testing::box;

// Largest |a_i − b_i| over max |a_i|: one relative measure for a whole field.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double diff = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  return scale > 0.0 ? diff / scale : diff;
}

std::vector<double> scaled(std::vector<double> v, double s) {
  for (double& x : v) x *= s;
  return v;
}

constexpr double kTight = 1e-12;  // measured: 0, doubling is exact in binary

// `touching`: the state has contacts (a billet's liquid cells may hold the grains apart).
void expect_same_kinematics(const Engine& thin, const Engine& thick, bool touching = true) {
  const Particles &p = thin.particles(), &q = thick.particles();
  for (auto field : {&Particles::x, &Particles::y, &Particles::angle, &Particles::vx,
                     &Particles::vy, &Particles::omega})
    EXPECT_LE(relative_difference(p.*field, q.*field), kTight);
  EXPECT_EQ(thin.time_step(), thick.time_step());
  EXPECT_NEAR(thin.critical_time_step(), thick.critical_time_step(),
              kTight * thin.critical_time_step());
  const Measures2D a = thin.measure(), b = thick.measure();
  EXPECT_GT(a.alignment, 0.0);
  EXPECT_NEAR(a.alignment, b.alignment, kTight * a.alignment);
  EXPECT_EQ(a.contacts, b.contacts);
  if (touching) {
    EXPECT_GT(a.contacts, 0u);
    EXPECT_GT(a.elastic_energy, 0.0);
  }
  // Forces and energies scale with the thickness.
  EXPECT_NEAR(2.0 * a.elastic_energy, b.elastic_energy, kTight * b.elastic_energy);
  EXPECT_LE(relative_difference(scaled(p.fx, 2.0), q.fx), kTight);
  EXPECT_LE(relative_difference(scaled(p.fy, 2.0), q.fy), kTight);
}

EngineParams capsule_params(double thickness) {
  EngineParams p = testing::thesis_params();
  p.count = 40;
  p.solid_fraction = 0.75;
  p.safety = 0.3;
  p.laws.normal_damping_ratio = p.laws.tangential_damping_ratio = 0.3;
  p.liquid = LiquidKind::kDrag;
  p.packing_stages = 4;
  p.thickness = thickness;
  return p;
}

TEST(Thickness, DoublingItChangesNoKinematicResultOfACapsuleAndDoublesTheForces) {
  Engine thin(capsule_params(1e-3)), thick(capsule_params(2e-3));
  for (Engine* e : {&thin, &thick}) {
    e->pack(box(3e-3, 3e-3));
    e->advance(box(3e-3 / 0.95, 0.95 * 3e-3), 5e-3);
  }
  const IncrementStats a = thin.advance(box(3e-3 / 0.9, 0.9 * 3e-3), 5e-3);
  const IncrementStats b = thick.advance(box(3e-3 / 0.9, 0.9 * 3e-3), 5e-3);
  expect_same_kinematics(thin, thick);
  EXPECT_GT(a.mean_wall_force, 0.0);
  EXPECT_NEAR(2.0 * a.mean_wall_force, b.mean_wall_force, kTight * b.mean_wall_force);
  EXPECT_NEAR(2.0 * thin.measure().interface_force, thick.measure().interface_force,
              kTight * thick.measure().interface_force);
  // The interface pressure is force over area: the same.
  const std::vector<double> pa = thin.segment_pressure(a), pb = thick.segment_pressure(b);
  EXPECT_GT(*std::max_element(pa.begin(), pa.end()), 0.0);
  EXPECT_LE(relative_difference(pa, pb), kTight);
}

EngineParams billet_params(double thickness, LiquidKind liquid) {
  EngineParams p = capsule_params(thickness);
  p.scene = SceneKind::kBillet;
  p.shape = GrainShape::kDisc;
  p.aspect_ratio = 1.0;
  p.count = 30;
  p.solid_fraction = 0.65;
  p.liquid = liquid;
  p.bulk_modulus = 1e9;
  return p;
}

void expect_billet_independent(LiquidKind liquid, bool touching) {
  Engine thin(billet_params(1e-3, liquid)), thick(billet_params(2e-3, liquid));
  IncrementStats a, b;
  for (Engine* e : {&thin, &thick}) {
    e->pack(box(2e-3, 2e-3));
    const double lo = e->dies().lower(), hi = e->dies().upper();
    (e == &thin ? a : b) = e->advance_dies(lo, hi - 0.05 * (hi - lo), 5e-3);
  }
  expect_same_kinematics(thin, thick, touching);
  EXPECT_NEAR(2.0 * a.mean_wall_force, b.mean_wall_force, kTight * b.mean_wall_force);
  ASSERT_NE(thin.liquid_cells(), nullptr);
  const std::vector<double>& pa = thin.liquid_cells()->cells().pressure;
  const std::vector<double>& pb = thick.liquid_cells()->cells().pressure;
  EXPECT_GT(*std::max_element(pa.begin(), pa.end()), 0.0);
  EXPECT_LE(relative_difference(pa, pb), kTight);
  const auto& fa = thin.liquid_cells()->loads().pressure_force;
  const auto& fb = thick.liquid_cells()->loads().pressure_force;
  ASSERT_EQ(fa.size(), fb.size());
  std::vector<double> xa, xb;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    xa.insert(xa.end(), {2.0 * fa[i].x, 2.0 * fa[i].y});
    xb.insert(xb.end(), {fb[i].x, fb[i].y});
  }
  EXPECT_LE(relative_difference(xa, xb), kTight);
}

TEST(Thickness, DoublingItChangesNoKinematicResultOfABilletWithLiquidCells) {
  expect_billet_independent(LiquidKind::kCells, false);
}

TEST(Thickness, DoublingItChangesNoKinematicResultOfABilletWithVolumeConstancy) {
  expect_billet_independent(LiquidKind::kCellsVolume, true);
}

}  // namespace
}  // namespace mushy::dem
