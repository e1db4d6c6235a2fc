#include "dem_service/engine2d/engine_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dem_service/common/growth_schedule.h"
#include "dem_service/common/param_text.h"
#include "dem_service/liquid/oseen_drag.h"

namespace mushy::dem {

void validate(const EngineParams& p) {
  require(p.count >= 1, "grains.count must be at least 1");
  require(p.solid_fraction > 0.0 && at_most(p.solid_fraction, 0.95),
          "grains.solid_fraction = " + message_text(p.solid_fraction) + ": must be in (0, 0.95]");
  require(p.aspect_ratio >= 1.0,
          "grains.aspect_ratio = " + message_text(p.aspect_ratio) + ": must be >= 1");
  require(p.shape != GrainShape::kDisc || p.aspect_ratio == 1.0,
          "grains.shape = disc needs grains.aspect_ratio = 1, got " + message_text(p.aspect_ratio));
  require(p.density > 0.0, "grains.density must be positive");
  require(p.thickness > 0.0, "geometry.thickness must be positive");
  require(p.friction >= 0.0 && p.wall_friction >= 0.0, "contact friction must be >= 0");
  require(p.liquid == LiquidKind::kNone || (p.liquid_viscosity > 0.0 && p.liquid_density > 0.0),
          "liquid.viscosity and liquid.density must be positive when liquid.model = drag");
  require(p.reynolds_limit > 0.0 && p.reynolds_limit < OseenDrag::singular_reynolds(),
          "liquid.reynolds_limit = " + message_text(p.reynolds_limit) + ": must be in (0, " +
              message_text(OseenDrag::singular_reynolds()) +
              "), where the Oseen denominator vanishes");
  require((p.liquid != LiquidKind::kCells && p.liquid != LiquidKind::kCellsVolume) ||
              p.shape == GrainShape::kDisc,
          "liquid.model = cells / cells-volume needs grains.shape = disc (the liquid cells of "
          "ellipses are not implemented yet)");
  require(p.liquid != LiquidKind::kCellsVolume || p.bulk_modulus > 0.0,
          "liquid.model = cells-volume needs a positive liquid.bulk_modulus");
  require(
      std::isfinite(p.pressure_time) && p.pressure_time >= 0.0,
      "liquid.pressure_time = " + message_text(p.pressure_time) + " s: must be >= 0 (0: per step)");
  require(p.safety > 0.0 && p.safety <= 1.0, "time.safety must be in (0, 1]");
  require(!p.time_step || *p.time_step > 0.0, "time.time_step must be positive");
  require(p.mass_scaling >= 1.0, "time.mass_scaling must be >= 1");
  require(p.time_scaling >= 1.0, "time.time_scaling must be >= 1");
  require(p.neighbour_skin > 0.0, "time.neighbour_skin must be positive");
  require(p.max_overlap > 0.0 && p.max_overlap <= 1.0, "time.max_overlap must be in (0, 1]");
  require(p.packing_initial_scale > 0.0 && p.packing_initial_scale <= 1.0,
          "packing.initial_scale must be in (0, 1]");
  require(p.packing_stages >= 1 && p.packing_stages <= kMaxGrowthStages,
          "packing.growth_stages = " + std::to_string(p.packing_stages) + ": must be in [1, " +
              std::to_string(kMaxGrowthStages) + "]");
  require(p.packing == PackingMethod::kGrowRelax || p.quench_interval >= 1,
          "packing.quench_interval must be >= 1 with packing.method = random-relax");
  require(p.packing_force_tolerance > 0.0, "packing.force_tolerance must be positive");
  require(p.grid_nx >= 1 && p.grid_ny >= 1, "metrics.grid must be at least 1 x 1");
  require(p.crop_samples >= 2, "metrics.crop_samples must be >= 2");
}

}  // namespace mushy::dem
