#include "dem_service/scenes/plane_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "dem_service/scenes/contract_fields.h"
#include "dem_service/scenes/scene_parameters.h"
#include "proto/wire/interface_kind.h"

namespace mushy::dem {
namespace {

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
  wire::check_interface_kind(s, false, "the plane-strain interface");
  if (s.coords_size() < 6 || s.coords_size() % 2 != 0)
    throw std::invalid_argument("interface state needs at least 3 nodes as x,y pairs, got " +
                                std::to_string(s.coords_size()) + " coordinates");
  std::vector<Vec2> poly(static_cast<std::size_t>(s.coords_size() / 2));
  for (std::size_t k = 0; k < poly.size(); ++k)
    poly[k] = {s.coords(static_cast<int>(2 * k)), s.coords(static_cast<int>(2 * k + 1))};
  return poly;
}

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

LiquidKind liquid_kind(v1::LiquidModel m) {
  switch (m) {
    case v1::LIQUID_MODEL_NONE:
      return LiquidKind::kNone;
    case v1::LIQUID_MODEL_DRAG:
      return LiquidKind::kDrag;
    case v1::LIQUID_MODEL_CELLS:
      return LiquidKind::kCells;
    case v1::LIQUID_MODEL_CELLS_VOLUME:
      return LiquidKind::kCellsVolume;
    default:
      throw std::invalid_argument("liquid.model must be none, drag, cells or cells-volume");
  }
}

void liquid_params_from(const v1::LiquidParams& l, EngineParams& p) {
  p.liquid = liquid_kind(l.model());
  p.bulk_modulus = l.bulk_modulus();
  if (l.global_bulk_modulus() != 0.0 || l.has_cavitation_pressure())
    throw std::invalid_argument(
        "liquid.global_bulk_modulus and liquid.cavitation_pressure apply to the 3D billet "
        "(geometry.dimension = axisymmetric, run.mode = none); the 2D cells have the per-cell "
        "liquid.bulk_modulus");
  constexpr double kDegree = 180.0 / 3.14159265358979323846;
  // As sent: liquid.min_angle = 0 deg is allowed and means no triangle is dropped for it.
  p.min_angle = l.min_angle() * kDegree;
  p.max_angle = l.max_angle() * kDegree;
  switch (l.free_surface()) {
    case v1::FREE_SURFACE_FLOOD_FILL:
    case v1::FREE_SURFACE_ALPHA_SHAPE:
      p.alpha_shape_surface = l.free_surface() == v1::FREE_SURFACE_ALPHA_SHAPE;
      break;
    default:
      contract::require_key_value(l.free_surface(), "liquid.free_surface");  // throws
  }
  if (l.alpha_radius_factor() > 0.0) p.alpha_radius_factor = l.alpha_radius_factor();
  p.atmospheric_pressure = l.atmospheric_pressure();
  if (l.has_pressure_time()) p.pressure_time = l.pressure_time();
  const bool capsule = p.scene == SceneKind::kCapsule;
  const bool cells = p.liquid == LiquidKind::kCells || p.liquid == LiquidKind::kCellsVolume;
  p.liquid_flow = liquid_flow(l, capsule, cells);
  p.liquid_follows_cavity = flow_follows_cavity(p.liquid_flow, capsule);
  p.liquid_follows_cells = flow_follows_cells(p.liquid_flow, capsule, cells);
  p.liquid_density = l.density();
  p.liquid_viscosity = l.viscosity();
  p.reynolds_limit = l.reynolds_limit();
}

v1::Frame frame_of(const Particles& p, const liquid::LiquidCells2D* cells) {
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

void fill_distribution(const Measures2D& m, v1::Distribution* d) {
  d->set_nx(static_cast<std::uint32_t>(m.grid.nx));
  d->set_ny(static_cast<std::uint32_t>(m.grid.ny));
  for (double v : m.grid.alignment) d->add_alignment(v);
  for (unsigned c : m.grid.count) d->add_count(c);
  for (double v : m.grid.solid_fraction) d->add_solid_fraction(v);
  d->set_x0(m.grid.lo.x);
  d->set_y0(m.grid.lo.y);
  d->set_x1(m.grid.hi.x);
  d->set_y1(m.grid.hi.y);
}

}  // namespace

EngineParams PlaneScene::params_from(const v1::DemSetup& s) {
  EngineParams p;
  common_params_from(s, p);
  p.scene = s.scene() == v1::SCENE_BILLET ? SceneKind::kBillet : SceneKind::kCapsule;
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
  liquid_params_from(s.liquid(), p);
  p.time_scaling = s.time().time_scaling();

  switch (s.packing().method()) {
    case v1::PACKING_METHOD_GROW_RELAX:
      p.packing = PackingMethod::kGrowRelax;
      break;
    case v1::PACKING_METHOD_RANDOM_RELAX:
      p.packing = PackingMethod::kRandomRelax;
      break;
    default:
      throw std::invalid_argument(
          "packing.method = " +
          contract::require_key_value(s.packing().method(), "packing.method") +
          ": plane-strain grains allow grow-relax, random-relax");
  }

  p.grid_nx = s.metrics().grid_nx();
  p.grid_ny = s.metrics().grid_ny();
  p.crop_samples = s.metrics().crop_samples();
  validate(p);
  return p;
}

PlaneScene::PlaneScene(const v1::DemSetup& setup) : engine_(params_from(setup)), liquid_(setup) {
  if (liquid_.active() && setup.scene() == v1::SCENE_BILLET)
    throw std::invalid_argument(
        "liquid.cavity_bulk_modulus needs a capsule scene (the billet's liquid has a free "
        "surface)");
}

v1::SetupReply PlaneScene::pack(const v1::DemSetup& setup, const ProgressFn& progress) {
  const PackingResult r = engine_.pack(polygon_of(setup.initial_interface()), progress);
  if (liquid_.active())
    liquid_.set_reference_volume(cavity_liquid_volume(setup.initial_interface(), r.solid_fraction,
                                                      engine_.params().thickness));
  v1::SetupReply reply;
  auto* k = reply.mutable_packing();
  fill_packing(r, k);
  // The 2D cells are built at the first step: none to report until then.
  if (const auto* cells = engine_.liquid_cells(); cells && cells->totals().cells > 0)
    fill_liquid_report(*cells, engine_.params().thickness, cells->stats().rebuilds, 0.0, 0.0,
                       k->mutable_liquid());
  *reply.mutable_frame() = frame();
  return reply;
}

v1::DemReport PlaneScene::advance(const v1::InterfaceState& to, double duration,
                                  const ProgressFn& progress) {
  const IncrementStats stats =
      engine_.has_polygon()
          ? engine_.advance(polygon_of(to), duration, progress)
          : engine_.advance_dies(to.lower_die(), to.upper_die(), duration, progress);
  return report(stats, to);
}

ParamList PlaneScene::parameters() const {
  return plane_parameters(engine_.params(), liquid_.modulus());
}

v1::Frame PlaneScene::frame() const {
  return frame_of(engine_.particles(), engine_.liquid_cells());
}

void PlaneScene::save(const std::string& tag) {
  saved_[tag] = engine_.save();
}

void PlaneScene::restore(const std::string& tag) {
  engine_.restore(saved_.at(tag));
}

void PlaneScene::write_state(StateWriter& w) const {
  engine_.write_state(w);
  liquid_.write(w);
}

void PlaneScene::read_state(const StateFile& file) {
  CavityLiquid liquid = liquid_;
  liquid.read(file);
  engine_.read_state(file);  // leaves the engine as it was when it throws
  liquid_ = liquid;
}

v1::DemReport PlaneScene::report(const IncrementStats& s, const v1::InterfaceState& at) const {
  const Measures2D m = engine_.measure();
  const EngineParams& p = engine_.params();
  v1::DemReport r;
  fill_grains_report(s, m, at, engine_.time(), r);
  r.set_crop_loss(m.crop_loss);
  r.set_alignment_cropped(m.alignment_cropped);
  for (double v : {m.crop.lo.x, m.crop.lo.y, m.crop.hi.x, m.crop.hi.y}) r.add_crop_rectangle(v);
  fill_distribution(m, r.mutable_distribution());
  // Pressure on the interface: the increment's mean normal wall force per unit wall area.
  const double pressure = s.mean_wall_force / (m.perimeter * p.thickness);
  r.set_mean_interface_pressure(pressure);
  const double p_liquid =
      liquid_.add_to(r, pressure, cavity_liquid_volume(at, m.solid_fraction, p.thickness));
  // Per segment: the same contact force, per segment area, plus the uniform liquid part, so
  // that their length-weighted mean is mean_interface_pressure.
  for (const double v : engine_.segment_pressure(s)) r.add_segment_pressure(v + p_liquid);
  r.set_interface_force(s.mean_wall_force);
  // Inertial number I = γ̇ d √(ρ/P): below ~1e-3 the flow is quasi-static.
  // Constant die speed: dr/dt = r/t, and the true strain rate is (dr/dt)/(1 − r).
  const double rate = p.time_scaling * (at.time() > 0.0 ? at.reduction() / at.time() : 0.0) /
                      std::max(1e-12, 1.0 - at.reduction());
  const double diameter = 2.0 * engine_.minor_semi_axis() * std::sqrt(p.aspect_ratio);
  r.set_inertial_number(
      pressure > 0.0 ? rate * diameter * std::sqrt(p.density * p.mass_scaling / pressure) : nan());
  if (const auto* cells = engine_.liquid_cells())
    fill_liquid_report(*cells, p.thickness, cells->stats().rebuilds, s.triangulation_time,
                       s.timings.liquid - s.triangulation_time, r.mutable_liquid());
  return r;
}

}  // namespace mushy::dem
