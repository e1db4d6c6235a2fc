#include "fem_service/backends/dealii/dealii_backend.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fem_service/backends/dealii/capsule_solver.h"
#include "proto/enum_names.h"

namespace mushy::fem {

struct DealiiBackend::Saved : State {
  std::unique_ptr<capsule::CapsuleSolver::Snapshot> snapshot;
  std::uint32_t increment = 0;
  capsule::IncrementReport last;
};

DealiiBackend::DealiiBackend(bool single_thread)
    : last_(std::make_unique<capsule::IncrementReport>()) {
  if (single_thread) capsule::set_thread_limit(1);
}
DealiiBackend::~DealiiBackend() = default;

double wall_thickness_for(double zeta, double w, double h, bool axisymmetric) {
  if (!(zeta > 0.0 && zeta < 1.0))
    throw std::invalid_argument("fem.capsule_volume_rate = " + std::to_string(100 * zeta) +
                                " % is not allowed: zeta = Vc / (V + Vc) must be in (0, 100) %");
  // Outer volume / magnet volume = 1 / (1 - zeta); increasing in t, so bisect.
  const double target = 1.0 / (1.0 - zeta);
  const auto ratio = [&](double t) {
    return axisymmetric ? (w + 2 * t) * (w + 2 * t) * (h + 2 * t) / (w * w * h)
                        : (w + 2 * t) * (h + 2 * t) / (w * h);
  };
  double lo = 0.0, hi = std::max(w, h);
  while (ratio(hi) < target) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

capsule::Parameters DealiiBackend::parameters_from(const v1::FemSetup& s) {
  using namespace capsule;
  const auto& g = s.geometry();
  const auto& d = s.dealii();
  const auto& st = s.stroke();
  Parameters p;
  if (g.dimension() == v1::DIMENSION_PLANE_STRAIN)
    p.geometry.dimension = Dimension::kPlaneStrain;
  else if (g.dimension() == v1::DIMENSION_AXISYMMETRIC)
    p.geometry.dimension = Dimension::kAxisymmetric;
  else
    throw std::invalid_argument(
        "geometry.dimension: the dealii backend needs plane-strain or axisymmetric");
  const bool axi = p.geometry.dimension == Dimension::kAxisymmetric;
  const double w = g.magnet_width(), h = g.magnet_height();
  if (!(w > 0.0) || !(h > 0.0))
    throw std::invalid_argument("geometry.magnet_width and magnet_height must be positive");
  if (!axi && !(g.thickness() > 0.0))
    throw std::invalid_argument("geometry.thickness must be positive");
  double wall = 0.0;
  if (d.has_wall_thickness()) {
    wall = d.wall_thickness();
    if (!(wall > 0.0))
      throw std::invalid_argument("fem.wall_thickness = " + std::to_string(wall) +
                                  " m is not allowed: must be positive");
  } else if (!(d.has_capsule_width() && d.has_capsule_height())) {
    wall = wall_thickness_for(d.capsule_volume_rate(), w, h, axi);
  }
  p.geometry.width = d.has_capsule_width() ? d.capsule_width() : w + 2 * wall;
  p.geometry.height = d.has_capsule_height() ? d.capsule_height() : h + 2 * wall;
  if (!(p.geometry.width > w))
    throw std::invalid_argument("geometry.magnet_width (" + std::to_string(w) +
                                " m) must be smaller than the capsule's width fem.capsule_width (" +
                                std::to_string(p.geometry.width) +
                                " m): the cavity would be "
                                "larger than the capsule");
  if (!(p.geometry.height > h))
    throw std::invalid_argument("geometry.magnet_height (" + std::to_string(h) +
                                " m) must be smaller than the capsule's height "
                                "fem.capsule_height (" +
                                std::to_string(p.geometry.height) +
                                " m): the cavity would be "
                                "larger than the capsule");
  p.geometry.cavity_width = w;
  p.geometry.cavity_height = h;
  p.geometry.thickness = axi ? 1.0 : g.thickness();

  p.material.flow_stress_constant = d.flow_stress_constant();
  p.material.hardening_exponent = d.strain_hardening_exponent();
  p.material.rate_exponent = d.strain_rate_exponent();
  p.material.strain_floor = d.strain_floor();
  p.material.cutoff_strain_rate = d.cutoff_strain_rate();
  p.material.compressibility = d.compressibility();
  switch (d.friction_law()) {
    case v1::FRICTION_LAW_FRICTION_FACTOR:
      p.friction.law = FrictionLaw::kFrictionFactor;
      break;
    case v1::FRICTION_LAW_COULOMB:
      p.friction.law = FrictionLaw::kCoulomb;
      break;
    default:
      throw std::invalid_argument(
          "fem.friction_law = " +
          contract::require_key_value(d.friction_law(), "fem.friction_law") +
          " has no translation in the dealii backend");
  }
  p.friction.coefficient = d.friction();
  p.friction.regularisation = d.friction_regularisation();
  p.dies.speed = st.die_speed();
  p.dies.angle = d.die_angle();
  p.mesh.element_size = d.element_size();
  p.mesh.min_quality = d.min_mesh_quality();
  p.remesh.quality = d.remesh_quality();
  p.remesh.min_angle = d.remesh_min_angle();
  p.remesh.max_remeshes = d.max_remeshes();
  p.remesh.volume_tolerance = d.remesh_volume_tolerance();
  p.remesh.mesher = d.mesher();
  p.newton.velocity_tolerance = d.velocity_tolerance();
  p.newton.force_tolerance = d.force_tolerance();
  p.newton.max_iterations = d.max_iterations();
  p.newton.direct_iterations = d.direct_iterations();
  p.newton.max_cuts = d.max_cuts();
  p.newton.max_reduction_step = d.max_reduction_step();
  if (!(st.final_reduction() > 0.0 && st.final_reduction() <= 0.9))
    throw std::invalid_argument("stroke.final_reduction must be in (0 %, 90 %]");
  if (st.increments() < 1) throw std::invalid_argument("stroke.increments must be at least 1");
  p.validate();
  return p;
}

ParamList DealiiBackend::parameters() const {
  const capsule::Parameters& p = params_;
  const bool axi = p.geometry.dimension == capsule::Dimension::kAxisymmetric;
  const bool coulomb = p.friction.law == capsule::FrictionLaw::kCoulomb;
  // fem.wall_thickness and fem.capsule_volume_rate are not listed: they become the capsule's
  // outer size (fem.capsule_width / capsule_height), which is what the solver holds.
  ParamList out = {
      {"fem.backend", name()},
      {"geometry.dimension", axi ? "axisymmetric" : "plane-strain"},
      {"geometry.magnet_width", param_text(p.geometry.cavity_width)},
      {"geometry.magnet_height", param_text(p.geometry.cavity_height)},
      {"stroke.final_reduction", param_text(setup_.stroke().final_reduction())},
      {"stroke.die_speed", param_text(p.dies.speed)},
      {"stroke.increments", param_text(setup_.stroke().increments())},
      {"fem.capsule_width", param_text(p.geometry.width)},
      {"fem.capsule_height", param_text(p.geometry.height)},
      {"fem.flow_stress_constant", param_text(p.material.flow_stress_constant)},
      {"fem.hardening_exponent", param_text(p.material.hardening_exponent)},
      {"fem.strain_rate_exponent", param_text(p.material.rate_exponent)},
      {"fem.strain_floor", param_text(p.material.strain_floor)},
      {"fem.cutoff_strain_rate", param_text(p.material.cutoff_strain_rate)},
      {"fem.compressibility", param_text(p.material.compressibility)},
      {"fem.friction_law", coulomb ? "coulomb" : "friction-factor"},
      {"fem.die_friction", param_text(p.friction.coefficient)},
      {"fem.friction_regularisation", param_text(p.friction.regularisation)},
      {"fem.die_angle", param_text(p.dies.angle)},
      {"fem.element_size", param_text(p.mesh.element_size)},
      {"fem.min_mesh_quality", param_text(p.mesh.min_quality)},
      {"fem.remesh_quality", param_text(p.remesh.quality)},
      {"fem.remesh_min_angle", param_text(p.remesh.min_angle)},
      {"fem.max_remeshes", param_text(p.remesh.max_remeshes)},
      {"fem.remesh_volume_tolerance", param_text(p.remesh.volume_tolerance)},
      {"fem.mesher", p.remesh.mesher},
      {"fem.velocity_tolerance", param_text(p.newton.velocity_tolerance)},
      {"fem.force_tolerance", param_text(p.newton.force_tolerance)},
      {"fem.max_iterations", param_text(p.newton.max_iterations)},
      {"fem.direct_iterations", param_text(p.newton.direct_iterations)},
      {"fem.max_cuts", param_text(p.newton.max_cuts)},
      {"fem.max_reduction_step", param_text(p.newton.max_reduction_step)},
  };
  if (!axi) out.emplace_back("geometry.thickness", param_text(p.geometry.thickness));
  return out;
}

v1::InterfaceState DealiiBackend::setup(const v1::FemSetup& s) {
  const capsule::Parameters p = parameters_from(s);
  setup_ = s;
  params_ = p;
  solver_ = std::make_unique<capsule::CapsuleSolver>(p);
  *last_ = capsule::IncrementReport{};
  last_->magnet_volume = solver_->magnet_volume();
  last_->capsule_volume = solver_->capsule_volume();
  increment_ = 0;
  return state(0, true);
}

v1::InterfaceState DealiiBackend::state(std::uint32_t increment, bool with_mesh) const {
  v1::InterfaceState s;
  s.set_increment(increment);
  s.set_time(solver_->time());
  s.set_reduction(solver_->reduction());
  s.set_dimension_nodes(2);
  const auto poly = solver_->interface_polygon();
  const auto n = static_cast<std::uint32_t>(poly.size());
  const bool meridian = setup_.geometry().dimension() == v1::DIMENSION_AXISYMMETRIC;
  s.set_meridian(meridian);
  for (std::uint32_t i = 0; i < n; ++i) {
    s.add_coords(poly[i].x);
    s.add_coords(poly[i].y);
    if (meridian && i + 1 == n) break;  // the meridian profile is open; the axis closes it
    s.add_segments(i);
    s.add_segments((i + 1) % n);
  }
  s.set_magnet_volume(solver_->magnet_volume());
  if (increment > 0) {
    s.set_magnet_pressure(last_->magnet_pressure);
    s.set_die_load(last_->die_load);
  }
  s.set_mesh_quality(solver_->mesh_quality());
  s.set_upper_die(solver_->upper_die_height());
  s.set_lower_die(solver_->lower_die_height());
  s.set_remeshes(solver_->remeshes());
  s.set_die_angle(setup_.dealii().die_angle());
  if (with_mesh) fill_mesh(*s.mutable_mesh());
  return s;
}

void DealiiBackend::fill_mesh(v1::FemMesh& m) const {
  const auto f = solver_->mesh_fields();
  for (const Vec2 x : f.vertices) {
    m.add_coords(x.x);
    m.add_coords(x.y);
  }
  for (const auto& c : f.cells)
    for (const unsigned v : c) m.add_cells(v);
  *m.mutable_effective_strain() = {f.effective_strain.begin(), f.effective_strain.end()};
  *m.mutable_strain_rate() = {f.strain_rate.begin(), f.strain_rate.end()};
  *m.mutable_flow_stress() = {f.flow_stress.begin(), f.flow_stress.end()};
  *m.mutable_mean_stress() = {f.mean_stress.begin(), f.mean_stress.end()};
  m.set_axisymmetric(setup_.geometry().dimension() == v1::DIMENSION_AXISYMMETRIC);
  m.set_generation(f.generation);
}

v1::InterfaceState DealiiBackend::advance(const v1::FemAdvance& a, wire::Progress& progress) {
  if (!solver_) throw std::logic_error("dealii backend: advance before setup");
  const auto n = setup_.stroke().increments();
  if (a.increment() > n)
    throw std::invalid_argument("increment " + std::to_string(a.increment()) +
                                " is past the last one (" + std::to_string(n) + ")");
  progress.set("dealii: increment " + std::to_string(a.increment()), 0.0);
  const double target = setup_.stroke().final_reduction() * a.increment() / n;
  if (a.has_prescribed_pressure() && a.segment_pressure_size() > 0)
    throw std::invalid_argument(
        "fem_advance: prescribed_pressure and segment_pressure are both set; they exclude each "
        "other (give one cavity pressure or one pressure per interface segment)");
  if (a.segment_pressure_size() > 0) {
    const std::vector<double> segment(a.segment_pressure().begin(), a.segment_pressure().end());
    *last_ = solver_->advance_with_segment_pressures(target, segment);
  } else {
    std::optional<double> pressure;
    if (a.has_prescribed_pressure()) pressure = a.prescribed_pressure();
    *last_ = solver_->advance_to(target, pressure);
  }
  increment_ = a.increment();
  progress.set("dealii: increment " + std::to_string(a.increment()), 1.0);
  return state(increment_, a.want_mesh());
}

std::unique_ptr<FemBackend::State> DealiiBackend::save() const {
  auto s = std::make_unique<Saved>();
  if (solver_) s->snapshot = solver_->save();
  s->increment = increment_;
  s->last = *last_;
  return s;
}

void DealiiBackend::restore(const State& state) {
  const auto& s = dynamic_cast<const Saved&>(state);
  if (solver_ && s.snapshot) solver_->restore(*s.snapshot);
  increment_ = s.increment;
  *last_ = s.last;
}

}  // namespace mushy::fem
