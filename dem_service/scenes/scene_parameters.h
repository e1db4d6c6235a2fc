#pragma once
// What a scene took from its setup, read back from the parameters it built (not from the setup
// message), by case-file key in canonical text (support/param_text.h): the SetupReply's
// parameters. A key fed by a hook (run.mode -> scene, liquid.viscous_moment ->
// drag_moment_coefficient) is listed with the value of the field it feeds.
#include <optional>
#include <string_view>

#include "dem_service/common/law_parameters.h"
#include "dem_service/engine2d/engine_params.h"
#include "dem_service/engine3d/engine3d_params.h"
#include "dem_service/scenes/billet3d.h"
#include "support/param_text.h"

namespace mushy::dem {

// The fields the 2D and 3D engines' parameters share by name.
template <class P>
void add_engine_parameters(const P& p, ParamList& out) {
  out.insert(out.end(), {
                            {"run.seed", param_text(p.seed)},
                            {"run.threads", param_text(p.threads)},
                            {"grains.count", param_text(p.count)},
                            {"grains.solid_fraction", param_text(p.solid_fraction)},
                            {"grains.aspect_ratio", param_text(p.aspect_ratio)},
                            {"grains.density", param_text(p.density)},
                            {"time.safety", param_text(p.safety)},
                            {"time.time_step", p.time_step ? param_text(*p.time_step) : "unset"},
                            {"time.mass_scaling", param_text(p.mass_scaling)},
                            {"time.neighbour_skin", param_text(p.neighbour_skin)},
                            {"time.max_overlap", param_text(p.max_overlap)},
                            {"packing.max_steps", param_text(p.packing_max_steps)},
                            {"packing.force_tolerance", param_text(p.packing_force_tolerance)},
                            {"packing.initial_scale", param_text(p.packing_initial_scale)},
                            {"packing.growth_stages", param_text(p.packing_stages)},
                            {"packing.quench_interval", param_text(p.quench_interval)},
                        });
  add_law_parameters(p, out);
}

// liquid.cavity_bulk_modulus of a capsule scene (CavityLiquid), "unset" without it.
inline std::string optional_text(const std::optional<double>& v) {
  return v ? param_text(*v) : "unset";
}

// The plane-strain scene (PlaneScene): the engine's parameters and the cavity liquid's modulus.
ParamList plane_parameters(const EngineParams& p, const std::optional<double>& cavity_modulus);
// The axisymmetric capsule (CapsuleScene3D); kernel: "sphere" or "spheroid".
ParamList capsule3d_parameters(const dem3d::Engine3DParams& p, std::string_view kernel,
                               std::uint32_t grid_nr, std::uint32_t grid_nz, double time_scaling,
                               const std::optional<double>& cavity_modulus);
// The 3D billet of spheres with liquid cells (BilletScene3D).
ParamList billet3d_parameters(const dem3d::Billet3DParams& b, std::uint32_t grid_nr,
                              std::uint32_t grid_nz, double time_scaling);

}  // namespace mushy::dem
