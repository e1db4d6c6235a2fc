// The mushy billet of thesis chapter 6, scaled down: spheres at 57 % upset between flat dies
// with the liquid cells' pressure, with both pressure models. Asserts what the models must do:
// volume constancy keeps the billet's volume within a stated tolerance over the stroke, the
// thesis's model lets it grow past that; no NaN; the bookkeeping (reductions, cell counts,
// time split) is consistent. Prints the measured numbers.
#include "dem_service/scenes/billet3d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem3d {
namespace {

namespace lq = mushy::dem::liquid;

// 80 grains, the full stroke to 50 %, the cells updated every step: ~3 s in Release, ~16 s
// under ASan+UBSan (the same run there).
constexpr std::uint32_t kGrains = 80;

// The billet's volume is its material: the grains still in it (in some liquid cell) plus the
// liquid of its cells (BilletRecord3D::material_volume). Volume constancy must keep it within
// kVolumeTolerance over the whole stroke to 50 %. Why 2 %: the billet-wide bulk term
// (K_g = 1e13 Pa) pays for the suction that holds the dilatancy (tens of GPa, the inertial
// stress level of the mass-scaled upset) with ~0.4 % of the liquid, i.e. ~0.2 % of the
// material, and one grain leaving the billet is 0.7 % of it; 2 % leaves room for two.
// Measured (Release, 80 grains): largest |M/M0 − 1| 0.0014 with volume constancy (its liquid
// within 0.5 %), 0.37 with the thesis's model (its liquid grows to 2.37x); see the printed lines.
constexpr double kVolumeTolerance = 0.02;
// The union of the liquid cells (the centres' hull less the trimmed surface cells, the measure
// of the first version) moves with the share of the surface grains inside the hull even when
// the material is kept: measured within 4.1 % with volume constancy, 1.60x with the thesis.
constexpr double kUnionTolerance = 0.06;

// The thesis case with 80 grains in a cylinder scaled to keep the grain size; to 50 %.
Billet3DParams small_billet(lq::PressureModel model) {
  Billet3DParams p = thesis_billet_3d(model, kGrains, 0.57);
  const double s = std::cbrt(kGrains / 357.0);
  p.radius *= s;
  p.height *= s;
  p.increments = 5;
  p.final_reduction = 0.5;
  p.update_interval = 1;
  p.settle_steps = 1000;
  p.engine.packing_max_steps = 20000;  // 80 spheres in this cylinder stall near 8 % overlap
  return p;
}

struct Outcome {
  double worst = 0.0;         // max |M/M0 − 1| of the material volume over the records
  double worst_union = 0.0;   // max |V/V0 − 1| of the cells' union
  double worst_liquid = 0.0;  // max |L/L0 − 1|
  double final_ratio = 0.0;   // M/M0 at the end
  std::uint64_t updates = 0, rebuilds = 0;
};

Outcome upset_and_check(lq::PressureModel model, const char* label) {
  Billet3D b(small_billet(model));
  const PackingResult3D packed = b.pack();
  EXPECT_LT(packed.max_overlap, 0.1);
  const auto& h = b.upset();
  const Billet3DParams& p = b.params();
  EXPECT_EQ(h.size(), p.increments + 1u);
  const BilletRecord3D& first = h.front();
  const double m0 = first.material_volume, v0 = first.billet_volume, l0 = first.liquid_volume;
  EXPECT_GT(l0, 0.0);
  EXPECT_EQ(first.detached, 0u);
  EXPECT_NEAR(first.grain_volume,
              kGrains * 4.0 / 3.0 * std::numbers::pi * std::pow(b.engine().particles().b[0], 3),
              1e-9 * first.grain_volume);
  Outcome run;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const BilletRecord3D& r = h[k];
    EXPECT_NEAR(r.reduction, p.final_reduction * k / p.increments, 1e-9);
    EXPECT_EQ(r.liquid_cells, r.interior + r.free_surface);
    EXPECT_EQ(r.cells, r.liquid_cells + r.removed);
    EXPECT_GT(r.liquid_cells, 0u);
    EXPECT_LE(r.billet_volume, r.hull_volume * (1.0 + 1e-12));
    EXPECT_LE(r.interior_volume, r.billet_volume * (1.0 + 1e-12));
    EXPECT_GT(r.liquid_volume, 0.0);
    EXPECT_LT(r.liquid_volume, r.billet_volume);
    EXPECT_NEAR(r.material_volume, r.grain_volume + r.liquid_volume, 1e-12 * r.material_volume);
    if (model == lq::PressureModel::kThesis) {
      EXPECT_EQ(r.global_pressure, 0.0);
    }
    for (double v : {r.billet_volume, r.mean_pressure, r.min_pressure, r.max_pressure, r.die_force,
                     r.max_speed, r.global_pressure})
      EXPECT_TRUE(std::isfinite(v)) << label << " increment " << k;
    EXPECT_LE(r.min_pressure, r.mean_pressure);
    EXPECT_GE(r.max_pressure, r.mean_pressure);
    if (k > 0) {
      EXPECT_GT(r.steps, 0u);
      EXPECT_GE(r.updates, r.steps / p.update_interval);
      EXPECT_NEAR(
          r.triangulation_seconds + r.pressure_seconds + r.coupling_seconds + r.rest_seconds,
          r.total_seconds, 1e-9 + 1e-6 * r.total_seconds);
      run.updates += r.updates;
      run.rebuilds += r.rebuilds;
    }
    run.worst = std::max(run.worst, std::abs(r.material_volume / m0 - 1.0));
    run.worst_union = std::max(run.worst_union, std::abs(r.billet_volume / v0 - 1.0));
    run.worst_liquid = std::max(run.worst_liquid, std::abs(r.liquid_volume / l0 - 1.0));
    std::printf(
        "[ measured ] %s: reduction %.2f, %zu liquid cells (%zu interior, %zu free surface, %zu "
        "removed), M/M0 %.4f, L/L0 %.4f, V/V0 (union) %.4f, global P %.4g Pa, mean P %.4g Pa, "
        "%zu detached, %llu updates, %llu rebuilds, %llu relocated\n",
        label, r.reduction, r.liquid_cells, r.interior, r.free_surface, r.removed,
        r.material_volume / m0, r.liquid_volume / l0, r.billet_volume / v0, r.global_pressure,
        r.mean_pressure, r.detached, static_cast<unsigned long long>(r.updates),
        static_cast<unsigned long long>(r.rebuilds), static_cast<unsigned long long>(r.relocated));
  }
  run.final_ratio = h.back().material_volume / m0;
  for (std::size_t i = 0; i < b.engine().particles().size(); ++i) {
    const Vec3 x = b.engine().particles().position(i);
    EXPECT_TRUE(std::isfinite(x.x + x.y + x.z)) << "grain " << i;
  }
  return run;
}

TEST(Billet3D, VolumeConstancyKeepsTheBilletVolumeAndTheThesisModelDoesNot) {
  const Outcome vc = upset_and_check(lq::PressureModel::kVolumeConstancy, "volume constancy");
  const Outcome th = upset_and_check(lq::PressureModel::kThesis, "thesis");
  std::printf(
      "[ measured ] largest |M/M0 - 1| over the stroke: volume constancy %.4f (tolerance %.2f), "
      "thesis %.4f; |L/L0 - 1| %.4f and %.4f; union |V/V0 - 1| %.4f and %.4f; final M/M0 %.4f "
      "and %.4f; rebuilds per update %.4f and %.4f\n",
      vc.worst, kVolumeTolerance, th.worst, vc.worst_liquid, th.worst_liquid, vc.worst_union,
      th.worst_union, vc.final_ratio, th.final_ratio,
      static_cast<double>(vc.rebuilds) / static_cast<double>(vc.updates),
      static_cast<double>(th.rebuilds) / static_cast<double>(th.updates));
  EXPECT_LT(vc.worst, kVolumeTolerance);
  EXPECT_LT(vc.worst_union, kUnionTolerance);
  // The thesis's model: the billet grows by more than 5 tolerances (measured 0.37: 18).
  EXPECT_GT(th.worst, 5.0 * kVolumeTolerance);
  EXPECT_GT(th.worst_union, kUnionTolerance);
  // The kept tetrahedralisation (kVerify): flips and relocations, rarely a rebuild (measured
  // 1.6 % and 0.95 % of the updates; before, with the margins, 99 %).
  EXPECT_LT(vc.rebuilds, vc.updates / 20);
  EXPECT_LT(th.rebuilds, th.updates / 20);
}

TEST(Billet3D, RefusesBadParametersAndUseBeforePacking) {
  Billet3DParams p = small_billet(lq::PressureModel::kThesis);
  p.die_speed = 0.0;
  EXPECT_THROW(Billet3D{p}, std::invalid_argument);
  p = small_billet(lq::PressureModel::kThesis);
  p.engine.liquid = LiquidKind3D::kDrag;
  p.engine.liquid_viscosity = 8e-3;
  EXPECT_THROW(Billet3D{p}, std::invalid_argument);
  p = small_billet(lq::PressureModel::kVolumeConstancy);
  p.liquid.bulk_modulus = 0.0;
  EXPECT_THROW(Billet3D{p}, std::invalid_argument);
  Billet3D b(small_billet(lq::PressureModel::kThesis));
  EXPECT_THROW(b.advance_to(0.1), std::logic_error);
  EXPECT_THROW(b.cells(), std::logic_error);
}

// liquid_follows_cells (issue 13, defect 2): the drag [6.5] acts relative to the liquid moving
// with the cells. A packed billet set moving rigidly: the liquid the drag sees moves with it at
// every grain in the liquid, so the drag is zero there; at rest (the thesis) it is not.
TEST(Billet3D, TheLiquidMovesWithTheCellsSoARigidTranslationIsNotDragged) {
  Billet3DParams p = small_billet(lq::PressureModel::kThesis);
  p.liquid_follows_cells = true;
  Billet3D b(p);
  b.pack();
  const Vec3 V{0.002, -0.001, 0.003};
  Particles3D& g = b.engine().particles();
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.vx[i] = V.x, g.vy[i] = V.y, g.vz[i] = V.z;
  }
  b.engine().run(1);
  const auto& u = b.cell_liquid_velocity();
  ASSERT_EQ(u.size(), g.size());
  std::vector<bool> on(g.size(), false);
  const auto& mesh = b.cells().cells();
  for (std::size_t c = 0; c < mesh.size(); ++c)
    if (lq::is_active(mesh.status[c]))
      for (int k : mesh.vertices[c]) on[k] = true;
  const lq::LiquidParameters& lp = b.cells().parameters();
  std::size_t checked = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!on[i]) continue;
    const lq::Vec3 relative{V.x - u[i].x, V.y - u[i].y, V.z - u[i].z};
    EXPECT_LT(norm(lq::drag_force_3d(lp, g.b[i], relative)),
              1e-12 * norm(lq::drag_force_3d(lp, g.b[i], {V.x, V.y, V.z})))
        << "grain " << i;
    ++checked;
  }
  EXPECT_GT(checked, kGrains / 2);
}

// A bulk modulus whose spring beats the contacts' critical step is refused with a message
// naming liquid.bulk_modulus.
TEST(Billet3D, RefusesABulkModulusTooStiffForTheTimeStep) {
  Billet3DParams p = small_billet(lq::PressureModel::kVolumeConstancy);
  p.liquid.bulk_modulus = 1e16;
  p.settle_steps = 0;
  p.engine.packing_max_steps = 500;
  Billet3D b(p);
  try {
    b.pack();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bulk_modulus"), std::string::npos) << e.what();
  }
}

// Issue 13, defect 4, in 3D: the mean pressure of the thesis model's billet per record at the
// step halved (engine safety 0.15 against 0.3), integrated per unit time (the default
// liquid.pressure_time) and per step (0): max |Δp| over the records / the peak |p|. Both billets
// start from one packing (pack_cylinder at safety 0.3, given to both by pack_from) and settle for
// the same time (the halved step's quench interval and settle steps doubled): the hcp-quench
// packing and the settle count steps (packing.max_steps, packing.quench_interval, spec section
// 5), so at another step they leave another billet, and that, not the pressures' integration,
// was what changed (below).
double pressure_change_on_halving(double pressure_time) {
  const Billet3DParams base = small_billet(lq::PressureModel::kThesis);
  SphereEngine packer(base.engine);
  packer.pack_cylinder(base.radius, base.height);
  std::vector<double> mean[2];
  const double safety[2] = {0.3, 0.15};
  for (int k = 0; k < 2; ++k) {
    Billet3DParams p = base;
    p.final_reduction = 0.1;
    p.increments = 4;
    p.engine.safety = safety[k];
    p.engine.quench_interval *= 1 + k;
    p.settle_steps *= 1 + k;
    p.liquid.pressure_time = pressure_time;
    Billet3D b(p);
    b.pack_from(packer.particles());
    EXPECT_NEAR(b.engine().time_step(), safety[k] / 0.3 * packer.time_step(),
                1e-12 * packer.time_step());
    EXPECT_THROW(b.pack_from(packer.particles()), std::logic_error);
    b.upset();
    for (std::size_t i = 1; i < b.history().size(); ++i)
      mean[k].push_back(b.history()[i].mean_pressure);
  }
  for (int k = 0; k < 2; ++k) {
    std::printf("[ measured ] pressure_time %g s, safety %.2f, mean pressure (Pa):", pressure_time,
                safety[k]);
    for (double v : mean[k]) std::printf(" %.4g", v);
    std::printf("\n");
  }
  double peak = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < std::min(mean[0].size(), mean[1].size()); ++i) {
    peak = std::max(peak, std::abs(mean[0][i]));
    diff = std::max(diff, std::abs(mean[1][i] - mean[0][i]));
  }
  return diff / peak;
}

// Measured (Release, 80 grains, 4 increments to 10 %, mean pressures about -30 Pa): per time
// 0.011, per step 0.14. The trajectory's own sensitivity is of that order: from the same packing
// a step 0.1 % shorter (safety 0.2997) moves the pressures by 0.026 per time, 0.040 per step, and
// the packed centres' x scaled by 1 + 1e-6 by 0.018. Before, each billet packed and settled at
// its own step: per time 1.66, per step 3.18 (at 0.15 the 20000 packing steps and the 50-step
// quenches are half the time: the settled billet kept overlaps and twice the grain speed; from
// one packing with the settle's quench interval left at 50 steps still 0.73). Each packed at its
// own step but with packing.max_steps, the quench interval and the settle steps doubled at the
// halved step (the same times): 0.061 per time, 0.15 per step. kStepTolerance: five times the
// measurement, twice the 0.1 % step change's; the per-step reading must exceed it (2.3 times),
// so the test tells the two readings apart.
constexpr double kStepTolerance = 0.06;

TEST(Billet3D, HalvingTheStepKeepsThePressuresPerTimeNotPerStep) {
  const double per_time = pressure_change_on_halving(lq::LiquidParameters{}.pressure_time);
  const double per_step = pressure_change_on_halving(0.0);
  std::printf(
      "[ measured ] max |dp| / peak on halving the step: per time %.3f, per step %.3f "
      "(tolerance %.2f)\n",
      per_time, per_step, kStepTolerance);
  EXPECT_LT(per_time, kStepTolerance);
  EXPECT_GT(per_step, kStepTolerance) << "the per-step reading no longer depends on the step?";
}

// Issue 17: a billet saved between increments (in memory, and as a state file read by a fresh
// billet that never packed) continues bit for bit: the grains, the liquid cells in their order,
// their pressures and the loads, the counters. The continuation relocates or flips cells, so
// the restored tetrahedralisation had to keep CGAL's storage order.
struct Snapshot3D {
  std::vector<std::vector<double>> grains;
  lq::CellMesh<lq::Vec3, 4> cells;
  std::vector<double> pressure_force;
  std::uint64_t updates = 0, rebuilds = 0, flips = 0, relocated = 0;
  double liquid_volume = 0.0, reference_volume = 0.0;
};

Snapshot3D snapshot(Billet3D& b) {
  Snapshot3D s;
  for (const auto* f : b.engine().particles().fields()) s.grains.emplace_back(f->begin(), f->end());
  const lq::LiquidCells3D& c = b.cells();
  s.cells = c.cells();
  for (const auto& f : c.loads().pressure_force)
    s.pressure_force.insert(s.pressure_force.end(), {f.x, f.y, f.z});
  s.updates = c.stats().updates;
  s.rebuilds = c.stats().rebuilds;
  s.flips = c.stats().flips_total;
  s.relocated = c.motion_stats().relocated_total;
  s.liquid_volume = c.totals().liquid_volume;
  s.reference_volume = c.totals().reference_volume;
  return s;
}

void expect_same(const Snapshot3D& a, const Snapshot3D& b) {
  EXPECT_EQ(a.grains, b.grains);
  EXPECT_EQ(a.cells.vertices, b.cells.vertices);
  EXPECT_EQ(a.cells.neighbours, b.cells.neighbours);
  EXPECT_EQ(a.cells.previous, b.cells.previous);
  EXPECT_EQ(a.cells.pressure, b.cells.pressure);
  EXPECT_EQ(a.cells.volume_strain, b.cells.volume_strain);
  EXPECT_EQ(a.pressure_force, b.pressure_force);
  EXPECT_EQ(a.updates, b.updates);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.flips, b.flips);
  EXPECT_EQ(a.relocated, b.relocated);
  EXPECT_EQ(a.liquid_volume, b.liquid_volume);
  EXPECT_EQ(a.reference_volume, b.reference_volume);
}

void expect_resumes(lq::PressureModel model) {
  Billet3DParams p = small_billet(model);
  p.update_interval = 2;  // a save between two updates holds the schedule and the held force
  Billet3D a(p);
  a.pack();
  a.advance_to(0.03);
  a.advance_to(0.06);
  const std::string saved = a.save();
  const std::string path =
      (std::filesystem::temp_directory_path() /
       ("mushy_billet3d_state_test_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".state"))
          .string();  // one file per test: ctest runs the liquid models' tests at once
  {
    dem::StateWriter w;
    a.write_state(w);
    w.write_file(path);
  }
  const std::uint64_t changes =
      a.cells().stats().flips_total + a.cells().motion_stats().relocated_total;
  std::vector<Snapshot3D> uninterrupted;
  for (const double r : {0.09, 0.12, 0.15}) {
    a.advance_to(r);
    uninterrupted.push_back(snapshot(a));
  }
  EXPECT_GT(a.cells().stats().flips_total + a.cells().motion_stats().relocated_total, changes)
      << "the cells never changed after the save";

  // Saving did not change the run: one that never saved is the same.
  Billet3D unsaved(p);
  unsaved.pack();
  unsaved.advance_to(0.03);
  unsaved.advance_to(0.06);
  std::size_t u = 0;
  for (const double r : {0.09, 0.12, 0.15}) {
    unsaved.advance_to(r);
    SCOPED_TRACE("never saved, reduction " + std::to_string(r));
    expect_same(uninterrupted[u++], snapshot(unsaved));
  }

  Billet3D b(p);
  b.read_state(dem::StateFile::read(path));
  std::size_t k = 0;
  for (const double r : {0.09, 0.12, 0.15}) {
    b.advance_to(r);
    SCOPED_TRACE("from the file, reduction " + std::to_string(r));
    expect_same(uninterrupted[k++], snapshot(b));
  }
  a.restore(saved);
  k = 0;
  for (const double r : {0.09, 0.12, 0.15}) {
    a.advance_to(r);
    SCOPED_TRACE("from memory, reduction " + std::to_string(r));
    expect_same(uninterrupted[k++], snapshot(a));
  }
}

TEST(Billet3D, SavedBilletWithThesisCellsResumesBitIdentically) {
  expect_resumes(lq::PressureModel::kThesis);
}

TEST(Billet3D, SavedBilletWithVolumeConstancyResumesBitIdentically) {
  expect_resumes(lq::PressureModel::kVolumeConstancy);
}

// A state file of another liquid model is refused, naming the key.
TEST(Billet3D, AStateFileOfAnotherLiquidModelIsRefused) {
  Billet3D a(small_billet(lq::PressureModel::kThesis));
  a.pack();
  const std::string bytes = a.save();
  Billet3D b(small_billet(lq::PressureModel::kVolumeConstancy));
  try {
    b.restore(bytes);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "liquid.model = cells, but this engine has liquid.model = cells-volume"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mushy::dem3d
