#include "dem_service/scenes/scene_parameters.h"

#include <numbers>

namespace mushy::dem {
namespace {

std::string grid_text(std::uint32_t nx, std::uint32_t ny) {
  return param_list_text({param_text(nx), param_text(ny)});
}

std::string method_text(bool perram_wertheim) {
  return perram_wertheim ? "perram-wertheim" : "common-normal";
}

// The liquid-cell and drag parameters of the 2D engine (liquid.*), SI as on the wire.
void add_plane_liquid(const EngineParams& p, ParamList& out) {
  static constexpr const char* kLiquid[] = {"none", "drag", "cells", "cells-volume"};
  // The engine holds the cells' angle criteria in degrees; the contract sends radians.
  constexpr double kDegree = 180.0 / std::numbers::pi;
  out.insert(out.end(),
             {
                 {"liquid.model", kLiquid[static_cast<int>(p.liquid)]},
                 {"liquid.flow", liquid_flow_text(p.liquid_flow)},
                 {"liquid.density", param_text(p.liquid_density)},
                 {"liquid.viscosity", param_text(p.liquid_viscosity)},
                 {"liquid.reynolds_limit", param_text(p.reynolds_limit)},
                 {"liquid.bulk_modulus", param_text(p.bulk_modulus)},
                 {"liquid.min_angle", param_text(p.min_angle / kDegree)},
                 {"liquid.max_angle", param_text(p.max_angle / kDegree)},
                 {"liquid.free_surface", p.alpha_shape_surface ? "alpha-shape" : "flood-fill"},
                 {"liquid.alpha_radius_factor", param_text(p.alpha_radius_factor)},
                 {"liquid.atmospheric_pressure", param_text(p.atmospheric_pressure)},
                 {"liquid.pressure_time", param_text(p.pressure_time)},
             });
}

// The 3D engine's own parameters beyond the shared ones (shape, contact method, drag, packing).
void add_engine3d(const dem3d::Engine3DParams& p, std::string_view kernel, ParamList& out) {
  add_engine_parameters(p, out);
  out.insert(
      out.end(),
      {
          {"geometry.dimension", "axisymmetric"},
          {"grains.shape", std::string(kernel)},
          {"contact.method", method_text(p.pair_method == dem3d::PairMethod3D::kPerramWertheim)},
          {"contact.max_iterations", param_text(p.contact_max_iterations)},
          {"contact.tolerance", param_text(p.contact_tolerance)},
          {"packing.method",
           p.packing == dem3d::PackingMethod3D::kHcpQuench ? "hcp-quench" : "grow-relax"},
      });
}

}  // namespace

ParamList plane_parameters(const EngineParams& p, const std::optional<double>& cavity_modulus) {
  ParamList out;
  add_engine_parameters(p, out);
  out.insert(out.end(),
             {
                 {"run.mode", p.scene == SceneKind::kBillet ? "billet" : "capsule"},
                 {"geometry.dimension", "plane-strain"},
                 {"geometry.thickness", param_text(p.thickness)},
                 {"grains.shape", p.shape == GrainShape::kDisc ? "disc" : "ellipse"},
                 {"contact.method", method_text(p.method == PairMethod::kPerramWertheim)},
                 {"contact.max_iterations", param_text(p.geometry.max_iterations)},
                 {"contact.tolerance", param_text(p.geometry.tolerance)},
                 {"time.time_scaling", param_text(p.time_scaling)},
                 {"packing.method",
                  p.packing == PackingMethod::kRandomRelax ? "random-relax" : "grow-relax"},
                 {"metrics.grid", grid_text(p.grid_nx, p.grid_ny)},
                 {"metrics.crop_samples", param_text(p.crop_samples)},
                 {"liquid.cavity_bulk_modulus", optional_text(cavity_modulus)},
             });
  add_plane_liquid(p, out);
  return out;
}

ParamList capsule3d_parameters(const dem3d::Engine3DParams& p, std::string_view kernel,
                               std::uint32_t grid_nr, std::uint32_t grid_nz, double time_scaling,
                               const std::optional<double>& cavity_modulus) {
  ParamList out;
  add_engine3d(p, kernel, out);
  out.insert(out.end(),
             {
                 {"run.mode", "capsule"},
                 {"time.time_scaling", param_text(time_scaling)},
                 {"metrics.grid", grid_text(grid_nr, grid_nz)},
                 {"liquid.cavity_bulk_modulus", optional_text(cavity_modulus)},
                 {"liquid.model", p.liquid == dem3d::LiquidKind3D::kDrag ? "drag" : "none"},
                 {"liquid.flow", liquid_flow_text(p.liquid_flow)},
                 {"liquid.viscosity", param_text(p.liquid_viscosity)},
                 {"liquid.drag_coefficient", param_text(p.drag_coefficient)},
                 {"liquid.viscous_moment", param_text(p.drag_moment_coefficient)},
             });
  return out;
}

ParamList billet3d_parameters(const dem3d::Billet3DParams& b, std::uint32_t grid_nr,
                              std::uint32_t grid_nz, double time_scaling) {
  namespace lq = liquid;
  ParamList out;
  add_engine3d(b.engine, "sphere", out);
  const lq::LiquidParameters& l = b.liquid;
  const bool cavitates = l.cavitation_pressure != std::numeric_limits<double>::infinity();
  out.insert(
      out.end(),
      {
          {"run.mode", "billet"},
          {"time.time_scaling", param_text(time_scaling)},
          {"metrics.grid", grid_text(grid_nr, grid_nz)},
          {"packing.settle_steps", param_text(b.settle_steps)},
          {"liquid.model",
           l.model == lq::PressureModel::kVolumeConstancy ? "cells-volume" : "cells"},
          {"liquid.flow", liquid_flow_text(b.engine.liquid_flow)},
          {"liquid.density", param_text(l.density)},
          {"liquid.viscosity", param_text(l.viscosity)},
          {"liquid.reynolds_limit", param_text(l.reynolds_limit)},
          {"liquid.free_surface",
           l.free_surface == lq::FreeSurfaceMethod::kAlphaShape ? "alpha-shape" : "flood-fill"},
          {"liquid.alpha_radius_factor", param_text(l.alpha_radius_factor)},
          {"liquid.atmospheric_pressure", param_text(l.atmospheric_pressure)},
          {"liquid.pressure_time", param_text(l.pressure_time)},
          {"liquid.bulk_modulus", param_text(l.bulk_modulus)},
          {"liquid.global_bulk_modulus", param_text(l.global_bulk_modulus)},
          {"liquid.cavitation_pressure", cavitates ? param_text(l.cavitation_pressure) : "unset"},
          {"liquid.update_interval", param_text(b.update_interval)},
      });
  return out;
}

}  // namespace mushy::dem
