#include "dem_service/service3d/billet_scene3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem_service/engine3d/metrics3d.h"
#include "dem_service/service3d/frame3d.h"
#include "dem_service/service3d/params3d.h"
#include "proto/wire/errors.h"

namespace mushy::dem {
namespace {

namespace lq = liquid;

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

// The cells' counts, volumes and volume-weighted interior pressures.
void fill_liquid_report(const lq::LiquidCells3D& cells, std::uint64_t rebuilds,
                        double triangulation_s, double pressure_s, v1::LiquidReport* l) {
  const lq::LiquidTotals& tot = cells.totals();
  const auto& mesh = cells.cells();
  l->set_cells(static_cast<std::uint32_t>(tot.cells));
  l->set_active(static_cast<std::uint32_t>(tot.active()));
  l->set_free_surface(static_cast<std::uint32_t>(tot.free_surface));
  l->set_liquid_volume(tot.liquid_volume);
  l->set_billet_volume(tot.billet_volume);
  double sum = 0.0, vol = 0.0, peak = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (mesh.status[c] != lq::CellStatus::kInterior) continue;
    sum += mesh.pressure[c] * mesh.shape[c].size;
    vol += mesh.shape[c].size;
    peak = std::max(peak, mesh.pressure[c]);
  }
  l->set_mean_pressure(vol > 0.0 ? sum / vol : nan());
  l->set_max_pressure(vol > 0.0 ? peak : nan());
  l->set_rebuilds(rebuilds);
  l->set_triangulation_time(triangulation_s);
  l->set_pressure_time(pressure_s);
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
  b.liquid.viscosity = l.viscosity();
  b.liquid.density = l.density();
  b.liquid.reynolds_limit = l.reynolds_limit();
  b.liquid.free_surface = l.free_surface() == "alpha-shape"
                              ? lq::FreeSurfaceMethod::kAlphaShape
                              : lq::FreeSurfaceMethod::kDegenerateFloodFill;
  if (l.alpha_radius_factor() > 0.0) b.liquid.alpha_radius_factor = l.alpha_radius_factor();
  b.liquid.atmospheric_pressure = l.atmospheric_pressure();
  b.liquid.model = l.model() == v1::LIQUID_MODEL_CELLS_VOLUME ? lq::PressureModel::kVolumeConstancy
                                                              : lq::PressureModel::kThesis;
  b.liquid.bulk_modulus = l.bulk_modulus();
  // [6.5] F = −c η r v: the contract's c, the cells' c/π.
  if (l.has_drag_coefficient())
    b.liquid.drag_coefficient_3d = l.drag_coefficient() / std::numbers::pi;
  b.viscous_moment = !l.has_drag_moment_coefficient() || l.drag_moment_coefficient() > 0.0;
  if (l.update_interval() > 0) b.update_interval = l.update_interval();
  if (s.packing().has_settle_steps()) b.settle_steps = s.packing().settle_steps();

  const auto& iface = s.initial_interface();
  double xlo = 1e300, xhi = -1e300;
  for (int k = 0; k < iface.coords_size() / 2; ++k)
    xlo = std::min(xlo, iface.coords(2 * k)), xhi = std::max(xhi, iface.coords(2 * k));
  b.radius = 0.5 * (xhi - xlo);
  b.height = iface.upper_die() - iface.lower_die();
  if (!(b.radius > 0.0 && b.height > 0.0) || iface.lower_die() != 0.0)
    throw std::invalid_argument(
        "a 3D billet is packed in the cylinder its initial interface outlines (x from -R to R, "
        "dies at 0 and H): got R = " +
        std::to_string(b.radius) + " m, dies at " + std::to_string(iface.lower_die()) + " and " +
        std::to_string(iface.upper_die()) + " m");
  b.die_speed = 1.0;  // unused: the service moves the dies over the contract's durations
  b.validate();
  return b;
}

BilletScene3D::BilletScene3D(const v1::DemSetup& setup) : params_(billet3d_params_from(setup)) {
  if (setup.metrics().grid_nx() > 0) grid_nr_ = setup.metrics().grid_nx();
  if (setup.metrics().grid_ny() > 0) grid_nz_ = setup.metrics().grid_ny();
  if (setup.time().time_scaling() > 0.0) time_scaling_ = setup.time().time_scaling();
  billet_ = std::make_unique<dem3d::Billet3D>(params_);
  volume0_ = std::numbers::pi * params_.radius * params_.radius * params_.height;
}

v1::SetupReply BilletScene3D::pack(const v1::DemSetup&, const Progress3DFn& progress) {
  const dem3d::PackingResult3D r = billet_->pack(progress);
  const auto& e = billet_->engine();
  v1::SetupReply reply;
  auto* k = reply.mutable_packing();
  k->set_steps(r.steps);
  k->set_wall_time(r.wall_time);
  k->set_max_overlap(r.max_overlap);
  k->set_mean_overlap(r.mean_overlap);
  k->set_residual_force(r.residual_force);
  k->set_solid_fraction(r.solid_fraction);
  k->set_alignment(r.alignment);
  k->set_converged(r.converged);
  k->set_grain_minor_semi_axis(r.minor_semi_axis);
  k->set_time_step(e.time_step());
  k->set_critical_time_step(e.critical_time_step());
  fill_liquid_report(billet_->cells(), billet_->cells().stats().rebuilds, 0.0, 0.0,
                     k->mutable_liquid());
  *reply.mutable_frame() = frame();
  return reply;
}

v1::DemReport BilletScene3D::advance(const v1::InterfaceState&, const v1::InterfaceState& to,
                                     double duration, const Progress3DFn& progress) {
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
  v1::DemReport r;
  r.set_increment(at.increment());
  r.set_time(e.time());
  r.set_reduction(at.reduction());
  r.set_steps(s.steps);
  r.set_time_step(s.time_step);
  r.set_alignment(m.alignment);
  r.set_crop_loss(nan());
  r.set_alignment_cropped(nan());
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    r_max = std::max(r_max, std::hypot(p.x[i], p.y[i]) + p.b[i]);
  const dem3d::GridRZ g =
      dem3d::alignment_grid_rz(p, grid_nr_, grid_nz_, r_max, e.dies().lower(), e.dies().upper());
  auto* d = r.mutable_distribution();
  d->set_nx(static_cast<std::uint32_t>(g.nr));
  d->set_ny(static_cast<std::uint32_t>(g.nz));
  for (double v : g.alignment) d->add_alignment(v);
  for (unsigned c : g.count) d->add_count(c);
  for (double v : g.solid_fraction) d->add_solid_fraction(v);
  d->set_x0(0.0);
  d->set_y0(g.z_lo);
  d->set_x1(g.r_max);
  d->set_y1(g.z_hi);
  // The die's mean force over the billet's mean cross-section at its initial volume.
  const double gap = e.dies().upper() - e.dies().lower();
  const double pressure = s.mean_die_force / (volume0_ / gap);
  r.set_mean_interface_pressure(pressure);
  r.set_interface_force(s.mean_die_force);
  r.set_kinetic_energy(m.kinetic_energy);
  r.set_elastic_energy(m.elastic_energy);
  r.set_energy_ratio(m.elastic_energy > 0.0 ? m.kinetic_energy / m.elastic_energy : nan());
  r.set_inertial_number(nan());
  r.set_contacts(m.contacts);
  r.set_wall_contacts(m.wall_contacts);
  r.set_max_overlap(std::max(s.max_overlap, m.max_overlap));
  r.set_mean_overlap(m.mean_overlap);
  r.set_contact_failures(s.geometry.failures + s.geometry.fallback_failures +
                         s.geometry.wall_failures);
  r.set_contact_evaluations(s.geometry.evaluations);
  auto* t = r.mutable_timings();
  t->set_neighbour(s.timings.neighbour);
  t->set_contact(s.timings.contact);
  t->set_liquid(s.timings.liquid);
  t->set_integrate(s.timings.integrate);
  t->set_total(s.timings.total);
  r.set_solid_fraction(nan());  // no enclosing wall; the cells' solid fraction is per cell

  fill_liquid_report(billet_->cells(), rebuilds, triangulation_s, pressure_s, r.mutable_liquid());
  return r;
}

v1::Frame BilletScene3D::frame() const {
  return frame_of_3d(billet_->engine().particles(), &billet_->cells());
}

void BilletScene3D::save(const std::string&) {
  throw wire::ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                           "the 3D billet cannot save its state: its liquid cells are not part of "
                           "it (a billet runs one-way; implicit coupling needs a capsule)");
}

void BilletScene3D::restore(const std::string& tag) {
  throw wire::ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no saved state '" + tag + "'");
}

}  // namespace mushy::dem
