#include "dem_service/engine3d/engine3d.h"

#include "dem_service/common/growth_schedule.h"
#include "dem_service/common/law_parameters.h"
#include "dem_service/common/param_text.h"
#include "dem_service/engine3d/engine3d_impl.h"

namespace mushy::dem3d {

using dem::message_text;
using dem::require;

std::vector<std::pair<std::string, std::string>> state_parameters_3d(const Engine3DParams& p,
                                                                     std::string_view kernel) {
  dem::StateParameters out = {
      {"grains.shape", std::string(kernel)},
      {"grains.count", std::to_string(p.count)},
      {"grains.aspect_ratio", param_text(p.aspect_ratio)},
      {"grains.density", param_text(p.density)},
      {"contact.method",
       p.pair_method == PairMethod3D::kCommonNormal ? "common-normal" : "perram-wertheim"},
      {"contact.max_iterations", std::to_string(p.contact_max_iterations)},
      {"contact.tolerance", param_text(p.contact_tolerance)},
      {"contact.secant_acceleration", p.contact_secant_acceleration ? "true" : "false"},
  };
  dem::add_law_parameters(p, out);
  out.insert(out.end(),
             {
                 {"liquid.model", p.liquid == LiquidKind3D::kDrag ? "drag" : "none"},
                 {"liquid.viscosity", param_text(p.liquid_viscosity)},
                 {"liquid.drag_coefficient", param_text(p.drag_coefficient)},
                 {"liquid.drag_moment_coefficient", param_text(p.drag_moment_coefficient)},
                 {"gravity", param_text(p.gravity.x) + " " + param_text(p.gravity.y) + " " +
                                 param_text(p.gravity.z)},
                 {"time.safety", param_text(p.safety)},
                 {"time.time_step", p.time_step ? param_text(*p.time_step) : "unset"},
                 {"time.mass_scaling", param_text(p.mass_scaling)},
                 {"time.neighbour_skin", param_text(p.neighbour_skin)},
                 {"time.max_overlap", param_text(p.max_overlap)},
             });
  return out;
}

void validate(const Engine3DParams& p) {
  require(p.solid_fraction >= 0.0 && dem::at_most(p.solid_fraction, 0.74),
          "grains.solid_fraction = " + message_text(p.solid_fraction) +
              ": must be in [0, 0.74] (0.74 is full close packing in 3D)");
  require(p.aspect_ratio >= 1.0,
          "grains.aspect_ratio = " + message_text(p.aspect_ratio) + ": must be >= 1");
  require(p.density > 0.0, "grains.density = " + message_text(p.density) + ": must be positive");
  require(p.friction >= 0.0 && p.wall_friction >= 0.0, "contact friction must be >= 0");
  require(p.contact_max_iterations >= 1 && p.contact_max_iterations <= 10000,
          "contact.max_iterations = " + std::to_string(p.contact_max_iterations) +
              ": must be in [1, 10000]");
  require(p.contact_tolerance > 0.0 && p.contact_tolerance < 0.1,
          "contact.tolerance = " + message_text(p.contact_tolerance) + ": must be in (0, 0.1)");
  require(p.liquid == LiquidKind3D::kNone || p.liquid_viscosity > 0.0,
          "liquid.viscosity = " + message_text(p.liquid_viscosity) +
              ": must be positive when liquid.model = drag");
  require(p.drag_coefficient > 0.0, "liquid.drag_coefficient must be positive (default 6 pi)");
  require(p.drag_moment_coefficient >= 0.0, "liquid.drag_moment_coefficient must be >= 0");
  require(std::isfinite(p.gravity.x + p.gravity.y + p.gravity.z), "gravity must be finite");
  require(p.safety > 0.0 && p.safety <= 1.0,
          "time.safety = " + message_text(p.safety) + ": must be in (0, 1]");
  require(!p.time_step || *p.time_step > 0.0, "time.time_step must be positive");
  require(p.mass_scaling >= 1.0,
          "time.mass_scaling = " + message_text(p.mass_scaling) + ": must be >= 1");
  require(p.neighbour_skin > 0.0, "time.neighbour_skin must be positive");
  require(p.max_overlap > 0.0 && p.max_overlap <= 1.0, "time.max_overlap must be in (0, 1]");
  require(p.quench_interval >= 1, "packing.quench_interval must be >= 1");
  require(p.packing_force_tolerance > 0.0, "packing.force_tolerance must be positive");
  require(p.packing_wall_margin >= 0.0 && p.packing_wall_margin <= 1.0,
          "packing.wall_margin = " + message_text(p.packing_wall_margin) + ": must be in [0, 1]");
  require(p.packing_initial_scale > 0.0 && p.packing_initial_scale <= 1.0,
          "packing.initial_scale must be in (0, 1]");
  require(p.packing_stages >= 1 && p.packing_stages <= dem::kMaxGrowthStages,
          "packing.growth_stages = " + std::to_string(p.packing_stages) + ": must be in [1, " +
              std::to_string(dem::kMaxGrowthStages) + "]");
}

template class Engine3D<SphereKernel>;

}  // namespace mushy::dem3d
