// The mushy billet of thesis chapter 6, scaled down: spheres at 57 % upset between flat dies
// with the liquid cells' pressure, with both pressure models. Asserts what the models must do:
// volume constancy keeps the billet's volume within a stated tolerance over the stroke, the
// thesis's model lets it grow past that; no NaN; the bookkeeping (reductions, cell counts,
// time split) is consistent. Prints the measured numbers.
#include "dem_service/engine3d/billet3d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mushy::dem3d {
namespace {

namespace lq = mushy::dem::liquid;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

constexpr std::uint32_t kGrains = 80;
// Largest |V/V0 − 1| of the liquid cells' volume over the stroke that volume constancy must keep.
// Measured (Release, 80 grains, K = 10 GPa): 0.29 with volume constancy, 0.60 with the thesis's
// model. Σ V_ref is now conserved across re-triangulations (ReferenceCarry::kConserveTotal), yet
// the cells' liquid still grows ~1.3-1.5x against a tensile mean pressure of −6 GPa; neither
// K up to 1e12 Pa nor the bulk term in free-surface cells helps (bench/billet3d_bench), so the
// tolerance is not tightened: the growth is not a bookkeeping drift of the references.
constexpr double kVolumeTolerance = 0.35;

// The thesis case with 80 grains in a cylinder scaled to keep the grain size; to 50 % (30 %
// under the sanitizers, which run ~20x slower).
Billet3DParams small_billet(lq::PressureModel model) {
  Billet3DParams p = thesis_billet_3d(model, kGrains, 0.57);
  const double s = std::cbrt(kGrains / 357.0);
  p.radius *= s;
  p.height *= s;
  p.increments = 5;
  p.final_reduction = kSanitized ? 0.3 : 0.5;
  p.update_interval = kSanitized ? 4 : 1;
  p.settle_steps = kSanitized ? 200 : 1000;
  p.engine.packing_max_steps = 20000;  // 80 spheres in this cylinder stall near 8 % overlap
  return p;
}

struct Outcome {
  double worst = 0.0;  // max |V/V0 − 1| over the records
  double final_ratio = 0.0;
};

Outcome upset_and_check(lq::PressureModel model, const char* label) {
  Billet3D b(small_billet(model));
  const PackingResult3D packed = b.pack();
  EXPECT_LT(packed.max_overlap, 0.1);
  const auto& h = b.upset();
  const Billet3DParams& p = b.params();
  EXPECT_EQ(h.size(), p.increments + 1u);
  const double v0 = h.front().billet_volume;
  EXPECT_GT(v0, 0.0);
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
    for (double v : {r.billet_volume, r.mean_pressure, r.min_pressure, r.max_pressure, r.die_force,
                     r.max_speed})
      EXPECT_TRUE(std::isfinite(v)) << label << " increment " << k;
    EXPECT_LE(r.min_pressure, r.mean_pressure);
    EXPECT_GE(r.max_pressure, r.mean_pressure);
    if (k > 0) {
      EXPECT_GT(r.steps, 0u);
      EXPECT_GE(r.updates, r.steps / p.update_interval);
      EXPECT_NEAR(
          r.triangulation_seconds + r.pressure_seconds + r.coupling_seconds + r.rest_seconds,
          r.total_seconds, 1e-9 + 1e-6 * r.total_seconds);
    }
    run.worst = std::max(run.worst, std::abs(r.billet_volume / v0 - 1.0));
    std::printf(
        "[ measured ] %s: reduction %.2f, %zu liquid cells (%zu interior, %zu free surface, %zu "
        "removed), V/V0 %.4f, interior/I0 %.4f, mean P %.4g Pa, %zu detached, %llu updates, "
        "%llu rebuilds\n",
        label, r.reduction, r.liquid_cells, r.interior, r.free_surface, r.removed,
        r.billet_volume / v0, r.interior_volume / h.front().interior_volume, r.mean_pressure,
        r.detached, static_cast<unsigned long long>(r.updates),
        static_cast<unsigned long long>(r.rebuilds));
  }
  run.final_ratio = h.back().billet_volume / v0;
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
      "[ measured ] largest |V/V0 - 1| over the stroke: volume constancy %.4f (tolerance %.2f), "
      "thesis %.4f; final V/V0 %.4f and %.4f\n",
      vc.worst, kVolumeTolerance, th.worst, vc.final_ratio, th.final_ratio);
  EXPECT_LT(vc.worst, kVolumeTolerance);
  EXPECT_GT(th.worst, kVolumeTolerance);
  EXPECT_GT(th.worst, 1.5 * vc.worst);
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

}  // namespace
}  // namespace mushy::dem3d
