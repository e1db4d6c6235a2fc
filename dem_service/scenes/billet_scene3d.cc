#include "dem_service/scenes/billet_scene3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem_service/metrics/metrics3d.h"
#include "dem_service/scenes/contract_fields.h"
#include "dem_service/scenes/params3d.h"
#include "dem_service/scenes/report3d.h"
#include "dem_service/scenes/scene_parameters.h"
#include "proto/wire/errors.h"
#include "proto/wire/interface_kind.h"

namespace mushy::dem {
namespace {

namespace lq = liquid;

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

dem3d::Billet3DParams billet3d_params_from(const v1::DemSetup& s) {
  if (s.grains().shape() != v1::GRAIN_SHAPE_SPHERE)
    throw std::invalid_argument(
        "a 3D billet (run.mode = none, geometry.dimension = axisymmetric) has spherical grains: "
        "grains.shape must be sphere");
  const auto& l = s.liquid();
  if (l.model() != v1::LIQUID_MODEL_CELLS && l.model() != v1::LIQUID_MODEL_CELLS_VOLUME)
    throw std::invalid_argument(
        "a 3D billet needs its liquid: liquid.model must be cells or cells-volume");
  dem3d::Billet3DParams b;
  b.engine = engine3d_params_from(s);
  b.liquid_follows_cells = flow_follows_cells(b.engine.liquid_flow, false, true);
  b.liquid.viscosity = l.viscosity();
  b.liquid.density = l.density();
  b.liquid.reynolds_limit = l.reynolds_limit();
  switch (l.free_surface()) {
    case v1::FREE_SURFACE_FLOOD_FILL:
      b.liquid.free_surface = lq::FreeSurfaceMethod::kDegenerateFloodFill;
      break;
    case v1::FREE_SURFACE_ALPHA_SHAPE:
      b.liquid.free_surface = lq::FreeSurfaceMethod::kAlphaShape;
      break;
    default:
      contract::require_key_value(l.free_surface(), "liquid.free_surface");  // throws
  }
  if (l.alpha_radius_factor() > 0.0) b.liquid.alpha_radius_factor = l.alpha_radius_factor();
  b.liquid.atmospheric_pressure = l.atmospheric_pressure();
  if (l.has_pressure_time()) b.liquid.pressure_time = l.pressure_time();
  b.liquid.model = l.model() == v1::LIQUID_MODEL_CELLS_VOLUME ? lq::PressureModel::kVolumeConstancy
                                                              : lq::PressureModel::kThesis;
  b.liquid.bulk_modulus = l.bulk_modulus();
  b.liquid.global_bulk_modulus = l.global_bulk_modulus();
  if (l.has_cavitation_pressure()) b.liquid.cavitation_pressure = l.cavitation_pressure();
  // [6.5] F = −c η r v: the contract's c, the cells' c/π; unset, the cells' shear part 4π.
  if (l.has_drag_coefficient())
    b.liquid.drag_coefficient_3d = l.drag_coefficient() / std::numbers::pi;
  b.viscous_moment = !l.has_drag_moment_coefficient() || l.drag_moment_coefficient() > 0.0;
  if (l.update_interval() > 0) b.update_interval = l.update_interval();
  if (s.packing().has_settle_steps()) b.settle_steps = s.packing().settle_steps();

  const auto& iface = s.initial_interface();
  wire::check_interface_kind(iface, true, "dem_setup.initial_interface");
  double xhi = 0.0;
  for (int k = 0; k < iface.coords_size() / 2; ++k) xhi = std::max(xhi, iface.coords(2 * k));
  b.radius = xhi;
  b.height = iface.upper_die() - iface.lower_die();
  if (!(b.radius > 0.0 && b.height > 0.0) || iface.lower_die() != 0.0)
    throw std::invalid_argument(
        "a 3D billet is packed in the cylinder its initial interface outlines (its meridian "
        "profile, ρ from 0 to R, dies at 0 and H): got R = " +
        std::to_string(b.radius) + " m, dies at " + std::to_string(iface.lower_die()) + " and " +
        std::to_string(iface.upper_die()) + " m");
  b.die_speed = 1.0;  // unused: the service moves the dies over the contract's durations
  b.validate();
  return b;
}

BilletScene3D::BilletScene3D(const v1::DemSetup& setup) : params_(billet3d_params_from(setup)) {
  if (setup.metrics().grid_nx() > 0) grid_nr_ = setup.metrics().grid_nx();
  if (setup.metrics().grid_ny() > 0) grid_nz_ = setup.metrics().grid_ny();
  time_scaling_ = time_scaling_from(setup.time());
  billet_ = std::make_unique<dem3d::Billet3D>(params_);
  volume0_ = std::numbers::pi * params_.radius * params_.radius * params_.height;
}

v1::SetupReply BilletScene3D::pack(const v1::DemSetup&, const ProgressFn& progress) {
  const dem3d::PackingResult3D r = billet_->pack(progress);
  v1::SetupReply reply;
  auto* k = reply.mutable_packing();
  fill_packing(r, k);
  fill_liquid_report(billet_->cells(), 1.0, billet_->cells().stats().rebuilds, 0.0, 0.0,
                     k->mutable_liquid());
  *reply.mutable_frame() = frame();
  return reply;
}

v1::DemReport BilletScene3D::advance(const v1::InterfaceState& to, double duration,
                                     const ProgressFn& progress) {
  const lq::TopologyStats before = billet_->cells().stats();
  if (progress) progress("upsetting", 0.0);
  const dem3d::IncrementStats3D s =
      billet_->engine().advance_dies(to.lower_die(), to.upper_die(), duration / time_scaling_);
  if (progress) progress("upsetting", 1.0);
  const lq::TopologyStats& after = billet_->cells().stats();
  return report(s, to, after.rebuilds - before.rebuilds,
                after.triangulation_seconds_total - before.triangulation_seconds_total,
                after.geometry_seconds_total - before.geometry_seconds_total +
                    after.pressure_seconds_total - before.pressure_seconds_total);
}

v1::DemReport BilletScene3D::report(const dem3d::IncrementStats3D& s, const v1::InterfaceState& at,
                                    std::uint64_t rebuilds, double triangulation_s,
                                    double pressure_s) const {
  const auto& e = billet_->engine();
  const dem3d::Measures3D m = e.measure();
  const dem3d::Particles3D& p = e.particles();
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    r_max = std::max(r_max, std::hypot(p.x[i], p.y[i]) + p.b[i]);
  const dem3d::GridRZ g =
      dem3d::alignment_grid_rz(p, grid_nr_, grid_nz_, r_max, e.dies().lower(), e.dies().upper());
  v1::DemReport r = grains_report_3d(s, m, g, at, e.time());
  // The die's mean force over the billet's mean cross-section at its initial volume.
  const double gap = e.dies().upper() - e.dies().lower();
  const double pressure = s.mean_die_force / (volume0_ / gap);
  r.set_mean_interface_pressure(pressure);
  r.set_interface_force(s.mean_die_force);
  r.set_inertial_number(nan());
  r.set_solid_fraction(nan());  // no enclosing wall; the cells' solid fraction is per cell

  fill_liquid_report(billet_->cells(), 1.0, rebuilds, triangulation_s, pressure_s,
                     r.mutable_liquid());
  return r;
}

v1::Frame BilletScene3D::frame() const {
  return frame_of_3d(billet_->engine().particles(), &billet_->cells());
}

ParamList BilletScene3D::parameters() const {
  return billet3d_parameters(billet_->params(), grid_nr_, grid_nz_, time_scaling_);
}

void BilletScene3D::save(const std::string& tag) {
  saved_[tag] = billet_->save();
}

void BilletScene3D::restore(const std::string& tag) {
  const auto it = saved_.find(tag);
  if (it == saved_.end())
    throw wire::ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no saved state '" + tag + "'");
  billet_->restore(it->second);
}

void BilletScene3D::write_state(dem::StateWriter& w) const {
  billet_->write_state(w);
}

void BilletScene3D::read_state(const dem::StateFile& file) {
  billet_->read_state(file);  // leaves the billet as it was when it throws
}

}  // namespace mushy::dem
