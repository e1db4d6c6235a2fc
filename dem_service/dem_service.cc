#include "dem_service/dem_service.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "dem_service/contract_fields.h"
#include "dem_service/engine3d/engine3d.h"
#include "proto/wire/errors.h"
#include "support/fault_injection.h"

namespace mushy::dem {
namespace {

using wire::ServiceError;

// The liquid of the cavity: its area less the grains' (solid fraction phi), times the thickness.
double cavity_liquid_volume(const v1::InterfaceState& s, double phi, double thickness) {
  double a2 = 0.0;
  const int n = s.coords_size() / 2;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a2 += s.coords(2 * i) * s.coords(2 * j + 1) - s.coords(2 * j) * s.coords(2 * i + 1);
  }
  return 0.5 * a2 * (1.0 - phi) * thickness;
}

std::vector<Vec2> polygon_of(const v1::InterfaceState& s) {
  if (s.coords_size() < 6 || s.coords_size() % 2 != 0)
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       "interface state needs at least 3 nodes as x,y pairs, got " +
                           std::to_string(s.coords_size()) + " coordinates");
  std::vector<Vec2> poly(static_cast<std::size_t>(s.coords_size() / 2));
  for (std::size_t k = 0; k < poly.size(); ++k)
    poly[k] = {s.coords(static_cast<int>(2 * k)), s.coords(static_cast<int>(2 * k + 1))};
  return poly;
}

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

EngineParams DemService::params_from(const v1::DemSetup& s) {
  EngineParams p;
  common_params_from(s, p);
  p.scene = s.scene() == v1::SCENE_BILLET ? Scene::kBillet : Scene::kCapsule;
  const auto& g = s.grains();
  switch (g.shape()) {
    case v1::GRAIN_SHAPE_ELLIPSE:
      p.shape = GrainShape::kEllipse;
      break;
    case v1::GRAIN_SHAPE_DISC:
      p.shape = GrainShape::kDisc;
      break;
    default:
      throw std::invalid_argument("grains.shape must be ellipse or disc");
  }
  if (s.dimension() != v1::DIMENSION_PLANE_STRAIN)
    throw std::invalid_argument(
        "this DEM engine is two-dimensional: geometry.dimension must be "
        "plane-strain");
  p.thickness = g.thickness();

  const auto& c = s.contact();
  p.method = pair_method_from(c.method(), PairMethod::kCommonNormal, PairMethod::kPerramWertheim);
  p.geometry.max_iterations = static_cast<int>(c.max_iterations());
  p.geometry.tolerance = c.tolerance();

  const auto& l = s.liquid();
  switch (l.model()) {
    case v1::LIQUID_MODEL_NONE:
      p.liquid = LiquidKind::kNone;
      break;
    case v1::LIQUID_MODEL_DRAG:
      p.liquid = LiquidKind::kDrag;
      break;
    case v1::LIQUID_MODEL_CELLS:
      p.liquid = LiquidKind::kCells;
      break;
    case v1::LIQUID_MODEL_CELLS_VOLUME:
      p.liquid = LiquidKind::kCellsVolume;
      break;
    default:
      throw std::invalid_argument("liquid.model must be none, drag, cells or cells-volume");
  }
  p.bulk_modulus = l.bulk_modulus();
  if (l.global_bulk_modulus() != 0.0 || l.has_cavitation_pressure())
    throw std::invalid_argument(
        "liquid.global_bulk_modulus and liquid.cavitation_pressure apply to the 3D billet "
        "(geometry.dimension = axisymmetric, run.mode = none); the 2D cells have the per-cell "
        "liquid.bulk_modulus");
  constexpr double kDegree = 180.0 / 3.14159265358979323846;
  if (l.min_angle() > 0.0) p.min_angle = l.min_angle() * kDegree;
  if (l.max_angle() > 0.0) p.max_angle = l.max_angle() * kDegree;
  if (!l.free_surface().empty() && l.free_surface() != "flood-fill" &&
      l.free_surface() != "alpha-shape")
    throw std::invalid_argument("liquid.free_surface = '" + l.free_surface() +
                                "': allowed are flood-fill, alpha-shape");
  p.alpha_shape_surface = l.free_surface() == "alpha-shape";
  if (l.alpha_radius_factor() > 0.0) p.alpha_radius_factor = l.alpha_radius_factor();
  p.atmospheric_pressure = l.atmospheric_pressure();
  p.liquid_density = l.density();
  p.liquid_viscosity = l.viscosity();
  p.reynolds_limit = l.reynolds_limit();

  p.time_scaling = s.time().time_scaling();

  const auto& k = s.packing();
  if (k.method() == "grow-relax")
    p.packing = PackingMethod::kGrowRelax;
  else if (k.method() == "random-relax")
    p.packing = PackingMethod::kRandomRelax;
  else
    throw std::invalid_argument("packing.method = '" + k.method() +
                                "': allowed are grow-relax, random-relax");

  p.grid_nx = s.metrics().grid_nx();
  p.grid_ny = s.metrics().grid_ny();
  p.crop_samples = s.metrics().crop_samples();
  validate(p);
  return p;
}

v1::Frame DemService::frame_of(const Particles& p, const liquid::LiquidCells2D* cells) {
  v1::Frame f;
  if (cells) {
    const auto& mesh = cells->cells();
    auto* l = f.mutable_liquid();
    for (std::size_t c = 0; c < mesh.size(); ++c) {
      for (int v : mesh.vertices[c]) l->add_vertices(static_cast<std::uint32_t>(v));
      l->add_pressure(mesh.pressure[c]);
      l->add_solid_fraction(mesh.solid_fraction[c]);
      l->add_status(static_cast<std::uint32_t>(mesh.status[c]));
    }
  }
  f.set_count(static_cast<std::uint32_t>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.add_position(p.x[i]);
    f.add_position(p.y[i]);
    f.add_angle(p.angle[i]);
    f.add_velocity(p.vx[i]);
    f.add_velocity(p.vy[i]);
    f.add_omega(p.omega[i]);
    f.add_force(p.fx[i]);
    f.add_force(p.fy[i]);
    f.add_semi_axes(p.a[i]);
    f.add_semi_axes(p.b[i]);
  }
  return f;
}

v1::Envelope DemService::handle(const v1::Envelope& request, wire::Progress& progress) {
  switch (request.payload_case()) {
    case v1::Envelope::kDemSetup:
      return setup(request.dem_setup(), progress);
    case v1::Envelope::kDemAdvance:
      return advance(request.dem_advance(), progress);
    case v1::Envelope::kSaveState:
      if (scene3d_) {
        try {
          if (!request.save_state().path().empty()) write_state_file(request.save_state().path());
        } catch (const std::invalid_argument& e) {
          throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
        }
        scene3d_->save(request.save_state().tag());
        return saved3d_.save(request.save_state().tag(), interface_, interface_.increment());
      }
      if (!engine_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "save_state before dem_setup");
      try {
        // The file first: a failed write must not look like a saved state.
        if (!request.save_state().path().empty()) write_state_file(request.save_state().path());
        return saved_.save(request.save_state().tag(), {engine_->save(), interface_},
                           interface_.increment());
      } catch (const std::invalid_argument& e) {
        throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
      }
    case v1::Envelope::kRestoreState: {
      const std::string& tag = request.restore_state().tag();
      if (scene3d_ && !request.restore_state().path().empty()) {
        const std::string& path = request.restore_state().path();
        if (!std::filesystem::exists(path))
          throw ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no state file '" + path + "'");
        try {
          read_state_file(path);
        } catch (const std::invalid_argument& e) {
          throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
        }
        scene3d_->save(tag);
        return saved3d_.save(tag, interface_, interface_.increment());
      }
      if (scene3d_) {
        const v1::InterfaceState& saved = saved3d_.find(tag);
        scene3d_->restore(tag);
        interface_ = saved;
        return saved3d_.ack(tag, interface_.increment());
      }
      if (const std::string& path = request.restore_state().path(); !path.empty()) {
        if (!engine_)
          throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                             "restore_state from '" + path +
                                 "' before dem_setup: set up the run first, or resume it with "
                                 "dem_setup.state_file");
        if (!std::filesystem::exists(path))
          throw ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no state file '" + path + "'");
        try {
          read_state_file(path);
          return saved_.save(tag, {engine_->save(), interface_}, interface_.increment());
        } catch (const std::invalid_argument& e) {
          throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
        }
      }
      const Saved& saved = saved_.find(tag);
      engine_->restore(saved.state);
      interface_ = saved.interface;
      return saved_.ack(tag, interface_.increment());
    }
    default:
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                         "dem_service does not serve this request; it serves dem_setup, "
                         "dem_advance, save_state, restore_state");
  }
}

v1::Envelope DemService::setup(const v1::DemSetup& s, wire::Progress& progress) {
  if (engine_ || scene3d_)
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "dem_setup was already served");
  if (s.dimension() == v1::DIMENSION_AXISYMMETRIC) return setup_3d(s, progress);
  EngineParams params;
  std::vector<Vec2> cavity;
  try {
    params = params_from(s);
    if (s.state_file().empty()) cavity = polygon_of(s.initial_interface());
    engine_ = std::make_unique<Engine>(params);
  } catch (const std::invalid_argument& e) {
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
  }
  if (!s.state_file().empty()) return resume(s);
  PackingResult r;
  try {
    r = engine_->pack(cavity, [&](const std::string& what, double f) { progress.set(what, f); });
  } catch (const std::invalid_argument& e) {
    engine_.reset();
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
  } catch (const NumericalError& e) {
    engine_.reset();
    throw ServiceError(v1::ERROR_CODE_NUMERICAL, e.what());
  }
  interface_ = s.initial_interface();
  if (s.liquid().has_cavity_bulk_modulus()) {
    const double k = s.liquid().cavity_bulk_modulus();
    if (!(k > 0.0) || s.scene() == v1::SCENE_BILLET) {
      engine_.reset();
      throw ServiceError(v1::ERROR_CODE_INVALID_SETUP,
                         "liquid.cavity_bulk_modulus must be positive and needs a capsule scene "
                         "(the billet's liquid has a free surface)");
    }
    cavity_bulk_modulus_ = k;
    liquid_volume0_ = cavity_liquid_volume(interface_, r.solid_fraction, params.thickness);
  }
  v1::Envelope reply;
  auto* out = reply.mutable_setup_reply();
  auto* k = out->mutable_packing();
  fill_packing(r, k);
  // The 2D cells are built at the first step: none to report until then.
  if (const auto* cells = engine_->liquid_cells(); cells && cells->totals().cells > 0)
    fill_liquid_report(*cells, params.thickness, cells->stats().rebuilds, 0.0, 0.0,
                       k->mutable_liquid());
  *out->mutable_frame() = frame_of(engine_->particles(), engine_->liquid_cells());
  *out->mutable_interface() = interface_;
  return reply;
}

v1::Envelope DemService::setup_3d(const v1::DemSetup& s, wire::Progress& progress) {
  std::unique_ptr<Scene3D> scene;
  v1::Envelope reply;
  try {
    scene = make_scene_3d(s);
    if (!s.state_file().empty()) {
      // Resumed: the grains, the walls, the clock and the interface come from the file.
      scene3d_ = std::move(scene);
      read_state_file(s.state_file());
      auto* out = reply.mutable_setup_reply();
      out->mutable_packing();  // present and empty: nothing was packed
      *out->mutable_frame() = scene3d_->frame();
      *out->mutable_interface() = interface_;
      return reply;
    }
    *reply.mutable_setup_reply() =
        scene->pack(s, [&](const std::string& what, double f) { progress.set(what, f); });
  } catch (const std::invalid_argument& e) {
    scene3d_.reset();
    interface_.Clear();
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
  } catch (const dem3d::NumericalError& e) {
    throw ServiceError(v1::ERROR_CODE_NUMERICAL, e.what());
  }
  scene3d_ = std::move(scene);
  interface_ = s.initial_interface();
  *reply.mutable_setup_reply()->mutable_interface() = interface_;
  return reply;
}

// DemSetup with a state file: the grains, the walls and the clock come from the file.
v1::Envelope DemService::resume(const v1::DemSetup& s) {
  try {
    read_state_file(s.state_file());
    const bool has_k = s.liquid().has_cavity_bulk_modulus();
    if (has_k != cavity_bulk_modulus_.has_value() ||
        (has_k && s.liquid().cavity_bulk_modulus() != *cavity_bulk_modulus_))
      throw std::invalid_argument(
          "state file '" + s.state_file() + "' was written " +
          (cavity_bulk_modulus_ ? "with liquid.cavity_bulk_modulus = " +
                                      std::to_string(*cavity_bulk_modulus_) + " Pa"
                                : std::string("without liquid.cavity_bulk_modulus")) +
          ", but this setup has " +
          (has_k ? std::to_string(s.liquid().cavity_bulk_modulus()) + " Pa" : "none") +
          ": resume with the case that wrote it");
  } catch (const std::invalid_argument& e) {
    engine_.reset();
    interface_.Clear();
    cavity_bulk_modulus_.reset();
    liquid_volume0_ = 0.0;
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
  }
  v1::Envelope reply;
  auto* out = reply.mutable_setup_reply();
  out->mutable_packing();  // present and empty: nothing was packed
  *out->mutable_frame() = frame_of(engine_->particles(), engine_->liquid_cells());
  *out->mutable_interface() = interface_;
  return reply;
}

void DemService::write_state_file(const std::string& path) const {
  StateWriter w;
  if (scene3d_)
    scene3d_->write_state(w);
  else
    engine_->write_state(w);
  w.begin_section("dem_service");
  w.put_string(interface_.SerializeAsString());
  w.put_bool(cavity_bulk_modulus_.has_value());
  w.put_f64(cavity_bulk_modulus_.value_or(0.0));
  w.put_f64(liquid_volume0_);
  w.end_section();
  w.write_file(path);
}

void DemService::read_state_file(const std::string& path) {
  const StateFile file = StateFile::read(path);
  StateReader r = file.section("dem_service");
  v1::InterfaceState interface;
  if (!interface.ParseFromString(r.get_string("interface")))
    r.fail("the interface is not a valid InterfaceState message");
  const bool has_k = r.get_bool("has_cavity_bulk_modulus");
  const double k = r.get_f64("cavity_bulk_modulus");
  const double v0 = r.get_f64("liquid_volume0");
  r.expect_end();
  // Both leave the engine / scene as it was when they throw.
  if (scene3d_)
    scene3d_->read_state(file);
  else
    engine_->read_state(file);
  interface_ = std::move(interface);
  cavity_bulk_modulus_ = has_k ? std::optional<double>(k) : std::nullopt;
  liquid_volume0_ = v0;
}

v1::Envelope DemService::advance(const v1::DemAdvance& a, wire::Progress& progress) {
  if (!engine_ && !scene3d_)
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "dem_advance before dem_setup");
  if (a.increment() != interface_.increment() + 1)
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       "dem_advance for increment " + std::to_string(a.increment()) +
                           ", expected " + std::to_string(interface_.increment() + 1));
  maybe_inject_fault("dem_advance", a.increment());
  const double duration = a.target().time() - interface_.time();
  if (!(duration > 0.0))
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       "interface time must increase between increments (got a step of " +
                           std::to_string(duration) + " s)");
  if (scene3d_) {
    v1::Envelope reply;
    try {
      *reply.mutable_dem_report() = scene3d_->advance(
          a.target(), duration, [&](const std::string& what, double f) { progress.set(what, f); });
    } catch (const dem3d::NumericalError& e) {
      throw ServiceError(v1::ERROR_CODE_NUMERICAL,
                         "increment " + std::to_string(a.increment()) + ": " + e.what());
    } catch (const std::invalid_argument& e) {
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
    }
    interface_ = a.target();
    if (a.want_frame()) *reply.mutable_dem_report()->mutable_frame() = scene3d_->frame();
    return reply;
  }
  IncrementStats stats;
  try {
    const ProgressFn report = [&](const std::string& what, double f) { progress.set(what, f); };
    stats = engine_->has_polygon()
                ? engine_->advance(polygon_of(a.target()), duration, report)
                : engine_->advance_dies(a.target().lower_die(), a.target().upper_die(), duration,
                                        report);
  } catch (const NumericalError& e) {
    throw ServiceError(v1::ERROR_CODE_NUMERICAL,
                       "increment " + std::to_string(a.increment()) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
  }
  interface_ = a.target();
  v1::Envelope reply;
  *reply.mutable_dem_report() = report(stats);
  if (a.want_frame())
    *reply.mutable_dem_report()->mutable_frame() =
        frame_of(engine_->particles(), engine_->liquid_cells());
  return reply;
}

v1::DemReport DemService::report(const IncrementStats& s) const {
  const Measures m = engine_->measure();
  const EngineParams& p = engine_->params();
  v1::DemReport r;
  r.set_increment(interface_.increment());
  r.set_time(engine_->time());
  r.set_reduction(interface_.reduction());
  r.set_steps(s.steps);
  r.set_time_step(s.time_step);
  r.set_alignment(m.alignment);
  r.set_crop_loss(m.crop_loss);
  r.set_alignment_cropped(m.alignment_cropped);
  for (double v : {m.crop.lo.x, m.crop.lo.y, m.crop.hi.x, m.crop.hi.y}) r.add_crop_rectangle(v);
  auto* d = r.mutable_distribution();
  d->set_nx(static_cast<std::uint32_t>(m.grid.nx));
  d->set_ny(static_cast<std::uint32_t>(m.grid.ny));
  for (double v : m.grid.alignment) d->add_alignment(v);
  for (unsigned c : m.grid.count) d->add_count(c);
  for (double v : m.grid.solid_fraction) d->add_solid_fraction(v);
  d->set_x0(m.grid.lo.x);
  d->set_y0(m.grid.lo.y);
  d->set_x1(m.grid.hi.x);
  d->set_y1(m.grid.hi.y);
  // Pressure on the interface: the increment's mean normal wall force per unit wall area.
  const double wall_area = m.perimeter * p.thickness;
  const double pressure = s.mean_interface_force / wall_area;
  r.set_mean_interface_pressure(pressure);
  if (cavity_bulk_modulus_) {
    // p = K (1 - V/V0): compression positive, uniform on the wall (no net force on a grain).
    const double v = cavity_liquid_volume(interface_, m.solid_fraction, p.thickness);
    const double p_liquid = *cavity_bulk_modulus_ * (1.0 - v / liquid_volume0_);
    r.set_contact_pressure(pressure);
    r.set_liquid_pressure(p_liquid);
    r.set_liquid_volume(v);
    r.set_mean_interface_pressure(pressure + p_liquid);
  }
  // Per segment: the same contact force, per segment area, plus the uniform liquid part, so
  // that their length-weighted mean is mean_interface_pressure.
  const double p_liquid = r.has_liquid_pressure() ? r.liquid_pressure() : 0.0;
  for (const double v : engine_->segment_pressure(s)) r.add_segment_pressure(v + p_liquid);
  r.set_interface_force(s.mean_interface_force);
  r.set_kinetic_energy(m.kinetic_energy);
  r.set_elastic_energy(m.elastic_energy);
  r.set_energy_ratio(m.elastic_energy > 0.0 ? m.kinetic_energy / m.elastic_energy : nan());
  // Inertial number I = γ̇ d √(ρ/P): below ~1e-3 the flow is quasi-static.
  // Constant die speed: dr/dt = r/t, and the true strain rate is (dr/dt)/(1 − r).
  const double rate = p.time_scaling *
                      (interface_.time() > 0.0 ? interface_.reduction() / interface_.time() : 0.0) /
                      std::max(1e-12, 1.0 - interface_.reduction());
  const double diameter = 2.0 * engine_->minor_semi_axis() * std::sqrt(p.aspect_ratio);
  r.set_inertial_number(
      pressure > 0.0 ? rate * diameter * std::sqrt(p.density * p.mass_scaling / pressure) : nan());
  r.set_contacts(m.contacts);
  r.set_wall_contacts(m.wall_contacts);
  r.set_max_overlap(std::max(s.max_overlap, m.max_overlap));
  r.set_mean_overlap(m.mean_overlap);
  r.set_contact_failures(s.contact_failures);
  r.set_contact_evaluations(s.contact_evaluations);
  r.set_drag_guard_hits(s.drag_guard_hits);
  fill_timings(s.timings, r.mutable_timings());
  r.set_solid_fraction(m.solid_fraction);
  if (const auto* cells = engine_->liquid_cells())
    fill_liquid_report(*cells, p.thickness, cells->stats().rebuilds, s.triangulation_time,
                       s.timings.liquid - s.triangulation_time, r.mutable_liquid());
  return r;
}

}  // namespace mushy::dem
