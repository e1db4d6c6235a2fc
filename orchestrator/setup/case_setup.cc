#include "orchestrator/setup/case_setup.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mushy::orchestrator {
namespace {

template <typename E>
E lookup(std::string_view key, const std::string& value,
         std::initializer_list<std::pair<std::string_view, E>> table) {
  for (const auto& [name, e] : table) {
    if (name == value) return e;
  }
  throw std::logic_error("case setup: " + std::string(key) + " = '" + value +
                         "' has no translation in case_setup.cc (schema and setup disagree)");
}

std::uint32_t u32(const Case& c, std::string_view key) {
  // The schema's ranges keep every integer key well inside uint32.
  return static_cast<std::uint32_t>(c.integer(key));
}

std::chrono::milliseconds millis(const Case& c, std::string_view key) {
  // Rounded up so that a positive time never becomes a zero timeout.
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::ceil(c.quantity(key) * 1e3)));
}

ServiceLocation location(const Case& c, const std::string& service) {
  ServiceLocation l;
  if (c.has(service + ".executable")) l.executable = c.string(service + ".executable");
  if (c.has(service + ".endpoint")) l.endpoint = c.string(service + ".endpoint");
  return l;
}

// output.frames_at left empty: a frame every 2 % of reduction and one at the end, so that
// the snapshots make a smooth movie.
std::vector<double> default_frames(double final_reduction) {
  constexpr double kStep = 0.02;
  std::vector<double> f;
  for (int k = 0; k * kStep <= final_reduction + 1e-12; ++k) f.push_back(k * kStep);
  if (f.back() < final_reduction - 1e-12) f.push_back(final_reduction);
  return f;
}

}  // namespace

v1::Dimension to_proto_dimension(const std::string& value) {
  return lookup<v1::Dimension>(
      "geometry.dimension", value,
      {{"plane-strain", v1::DIMENSION_PLANE_STRAIN}, {"axisymmetric", v1::DIMENSION_AXISYMMETRIC}});
}

v1::GrainShape to_proto_grain_shape(const std::string& value) {
  return lookup<v1::GrainShape>("grains.shape", value,
                                {{"ellipse", v1::GRAIN_SHAPE_ELLIPSE},
                                 {"disc", v1::GRAIN_SHAPE_DISC},
                                 {"spheroid", v1::GRAIN_SHAPE_SPHEROID},
                                 {"sphere", v1::GRAIN_SHAPE_SPHERE}});
}

v1::ContactMethod to_proto_contact_method(const std::string& value) {
  return lookup<v1::ContactMethod>("contact.method", value,
                                   {{"common-normal", v1::CONTACT_METHOD_COMMON_NORMAL},
                                    {"perram-wertheim", v1::CONTACT_METHOD_PERRAM_WERTHEIM}});
}

v1::LiquidModel to_proto_liquid_model(const std::string& value) {
  return lookup<v1::LiquidModel>("liquid.model", value,
                                 {{"none", v1::LIQUID_MODEL_NONE},
                                  {"drag", v1::LIQUID_MODEL_DRAG},
                                  {"cells", v1::LIQUID_MODEL_CELLS},
                                  {"cells-volume", v1::LIQUID_MODEL_CELLS_VOLUME}});
}

CouplingMode to_coupling_mode(const std::string& value) {
  return lookup<CouplingMode>("run.mode", value,
                              {{"one-way", CouplingMode::kOneWay},
                               {"two-way-explicit", CouplingMode::kTwoWayExplicit},
                               {"two-way-implicit", CouplingMode::kTwoWayImplicit},
                               {"none", CouplingMode::kNone},
                               {"fem-only", CouplingMode::kFemOnly},
                               {"replay", CouplingMode::kReplay}});
}

v1::FemSetup make_fem_setup(const Case& c) {
  v1::FemSetup s;
  s.set_backend(c.string("fem.backend"));
  auto* g = s.mutable_geometry();
  g->set_dimension(to_proto_dimension(c.string("geometry.dimension")));
  g->set_magnet_width(c.quantity("geometry.magnet_width"));
  g->set_magnet_height(c.quantity("geometry.magnet_height"));
  g->set_thickness(c.quantity("geometry.thickness"));
  auto* st = s.mutable_stroke();
  st->set_final_reduction(c.quantity("stroke.final_reduction"));
  st->set_die_speed(c.quantity("stroke.die_speed"));
  st->set_increments(u32(c, "stroke.increments"));
  auto* k = s.mutable_kinematic();
  k->set_barrelling(c.number("fem.barrelling"));
  k->set_nodes_per_side(u32(c, "fem.nodes_per_side"));
  k->set_hold_pressure(c.quantity("fem.hold_pressure"));
  k->set_capsule_viscosity(c.quantity("fem.capsule_viscosity"));
  fill_dealii_params(c, *s.mutable_dealii());
  return s;
}

void fill_dealii_params(const Case& c, v1::DealiiParams& d) {
  d.set_flow_stress_constant(c.quantity("fem.flow_stress_constant"));
  d.set_strain_hardening_exponent(c.number("fem.hardening_exponent"));
  d.set_strain_rate_exponent(c.number("fem.strain_rate_exponent"));
  d.set_strain_floor(c.number("fem.strain_floor"));
  d.set_cutoff_strain_rate(c.quantity("fem.cutoff_strain_rate"));
  d.set_compressibility(c.number("fem.compressibility"));
  d.set_friction_law(c.string("fem.friction_law"));
  d.set_friction(c.number("fem.die_friction"));
  d.set_friction_regularisation(c.number("fem.friction_regularisation"));
  d.set_die_angle(c.quantity("fem.die_angle"));
  d.set_capsule_volume_rate(c.quantity("fem.capsule_volume_rate"));
  if (c.has("fem.wall_thickness")) d.set_wall_thickness(c.quantity("fem.wall_thickness"));
  if (c.has("fem.capsule_width")) d.set_capsule_width(c.quantity("fem.capsule_width"));
  if (c.has("fem.capsule_height")) d.set_capsule_height(c.quantity("fem.capsule_height"));
  d.set_element_size(c.quantity("fem.element_size"));
  d.set_min_mesh_quality(c.number("fem.min_mesh_quality"));
  d.set_velocity_tolerance(c.number("fem.velocity_tolerance"));
  d.set_force_tolerance(c.number("fem.force_tolerance"));
  d.set_max_iterations(u32(c, "fem.max_iterations"));
  d.set_direct_iterations(u32(c, "fem.direct_iterations"));
  d.set_max_cuts(u32(c, "fem.max_cuts"));
  d.set_max_reduction_step(c.quantity("fem.max_reduction_step"));
  d.set_remesh_quality(c.number("fem.remesh_quality"));
  d.set_remesh_min_angle(c.quantity("fem.remesh_min_angle"));
  d.set_max_remeshes(u32(c, "fem.max_remeshes"));
  d.set_remesh_volume_tolerance(c.number("fem.remesh_volume_tolerance"));
  d.set_mesher(c.string("fem.mesher"));
}

v1::DemSetup make_dem_setup(const Case& c) {
  v1::DemSetup s;
  s.set_seed(static_cast<std::uint64_t>(c.integer("run.seed")));
  s.set_dimension(to_proto_dimension(c.string("geometry.dimension")));

  auto* g = s.mutable_grains();
  g->set_shape(to_proto_grain_shape(c.string("grains.shape")));
  g->set_count(u32(c, "grains.count"));
  g->set_solid_fraction(c.quantity("grains.solid_fraction"));
  g->set_aspect_ratio(c.number("grains.aspect_ratio"));
  g->set_density(c.quantity("grains.density"));
  g->set_thickness(c.quantity("geometry.thickness"));

  auto* ct = s.mutable_contact();
  ct->set_method(to_proto_contact_method(c.string("contact.method")));
  ct->set_normal_law(c.string("contact.normal_law"));
  ct->set_tangential_law(c.string("contact.tangential_law"));
  ct->set_normal_stiffness(c.quantity("contact.normal_stiffness"));
  ct->set_tangential_stiffness(c.quantity("contact.tangential_stiffness"));
  ct->set_friction(c.number("contact.friction"));
  ct->set_wall_friction(c.number("contact.wall_friction"));
  ct->set_normal_damping_ratio(c.number("contact.normal_damping_ratio"));
  ct->set_tangential_damping_ratio(c.number("contact.tangential_damping_ratio"));
  ct->set_max_iterations(u32(c, "contact.max_iterations"));
  ct->set_tolerance(c.number("contact.tolerance"));

  auto* l = s.mutable_liquid();
  l->set_model(to_proto_liquid_model(c.string("liquid.model")));
  l->set_density(c.quantity("liquid.density"));
  l->set_viscosity(c.quantity("liquid.viscosity"));
  l->set_reynolds_limit(c.number("liquid.reynolds_limit"));
  l->set_bulk_modulus(c.quantity("liquid.bulk_modulus"));
  if (c.has("liquid.cavity_bulk_modulus"))
    l->set_cavity_bulk_modulus(c.quantity("liquid.cavity_bulk_modulus"));
  l->set_min_angle(c.quantity("liquid.min_angle"));
  l->set_max_angle(c.quantity("liquid.max_angle"));
  l->set_free_surface(c.string("liquid.free_surface"));
  l->set_alpha_radius_factor(c.number("liquid.alpha_radius_factor"));
  l->set_atmospheric_pressure(c.quantity("liquid.atmospheric_pressure"));
  if (c.has("liquid.drag_coefficient"))
    l->set_drag_coefficient(c.number("liquid.drag_coefficient"));
  if (const std::string m = c.string("liquid.viscous_moment"); m != "auto")
    l->set_drag_moment_coefficient(m == "on" ? 8.0 * std::numbers::pi : 0.0);  // [6.6]
  l->set_update_interval(u32(c, "liquid.update_interval"));
  l->set_pressure_time(c.quantity("liquid.pressure_time"));
  l->set_global_bulk_modulus(c.quantity("liquid.global_bulk_modulus"));
  if (c.has("liquid.cavitation_pressure"))
    l->set_cavitation_pressure(c.quantity("liquid.cavitation_pressure"));
  // Without a capsule the grains are a billet between flat dies.
  s.set_scene(to_coupling_mode(c.string("run.mode")) == CouplingMode::kNone ? v1::SCENE_BILLET
                                                                            : v1::SCENE_CAPSULE);

  auto* t = s.mutable_time();
  t->set_safety(c.number("time.safety"));
  if (c.has("time.time_step")) t->set_time_step(c.quantity("time.time_step"));
  t->set_mass_scaling(c.number("time.mass_scaling"));
  t->set_time_scaling(c.number("time.time_scaling"));
  t->set_neighbour_skin(c.number("time.neighbour_skin"));
  t->set_max_overlap(c.number("time.max_overlap"));

  auto* p = s.mutable_packing();
  p->set_method(c.string("packing.method"));
  p->set_max_steps(u32(c, "packing.max_steps"));
  p->set_force_tolerance(c.number("packing.force_tolerance"));
  p->set_initial_scale(c.number("packing.initial_scale"));
  p->set_growth_stages(u32(c, "packing.growth_stages"));
  p->set_quench_interval(u32(c, "packing.quench_interval"));
  p->set_settle_steps(static_cast<std::uint64_t>(c.integer("packing.settle_steps")));

  auto* m = s.mutable_metrics();
  const auto grid = c.integer_list("metrics.grid");
  m->set_grid_nx(static_cast<std::uint32_t>(grid.at(0)));
  m->set_grid_ny(static_cast<std::uint32_t>(grid.at(1)));
  m->set_crop_samples(u32(c, "metrics.crop_samples"));
  return s;
}

RunSettings make_run_settings(const Case& c) {
  RunSettings r;
  r.name = c.string("run.name");
  r.seed = static_cast<std::uint64_t>(c.integer("run.seed"));
  r.mode = to_coupling_mode(c.string("run.mode"));
  r.output_dir = c.string("run.output_dir");
  r.frames_at = c.quantity_list("output.frames_at");
  if (r.frames_at.empty()) r.frames_at = default_frames(c.quantity("stroke.final_reduction"));
  r.plots = c.boolean("output.plots");
  r.pipeline = c.boolean("run.pipeline");
  r.progress = c.boolean("output.progress");
  r.transport.liveness = millis(c, "transport.liveness");
  r.transport.heartbeat = millis(c, "transport.heartbeat");
  r.transport.startup_timeout = millis(c, "transport.startup_timeout");
  r.transport.retries = static_cast<int>(c.integer("transport.retries"));
  r.transport.max_message_size = static_cast<std::size_t>(c.integer("transport.max_message_size"))
                                 << 20;  // MiB
  r.fem = location(c, "fem");
  r.dem = location(c, "dem");
  r.final_reduction = c.quantity("stroke.final_reduction");
  r.increments = u32(c, "stroke.increments");
  if (r.mode == CouplingMode::kReplay) {
    if (!c.has("run.replay_from"))
      throw std::invalid_argument(
          "run.mode = replay needs run.replay_from (an earlier run's "
          "results.h5)");
    r.replay_from = c.string("run.replay_from");
  }
  auto& cp = r.coupling;
  cp.per_segment = c.string("coupling.pressure") == "segments";
  cp.acceleration = c.string("coupling.acceleration");
  cp.volume_held_predictor = c.string("coupling.predictor") == "volume-held";
  cp.compliance_first_step = c.string("coupling.first_step") == "compliance";
  if (c.has("liquid.cavity_bulk_modulus"))
    cp.liquid_bulk_modulus = c.quantity("liquid.cavity_bulk_modulus");
  cp.relaxation = c.number("coupling.relaxation");
  cp.max_iterations = u32(c, "coupling.max_iterations");
  cp.pressure_tolerance = c.number("coupling.pressure_tolerance");
  cp.pressure_scale = c.quantity("coupling.pressure_scale");
  cp.displacement_tolerance = c.number("coupling.displacement_tolerance");
  cp.fail_on_no_convergence = c.string("coupling.on_no_convergence") == "fail";
  cp.iqn_reuse = static_cast<int>(c.integer("coupling.iqn_reuse"));
  if (c.has("coupling.initial_pressure"))
    cp.initial_pressure = c.quantity("coupling.initial_pressure");
  if (is_two_way(r.mode)) {
    if (!c.has("liquid.cavity_bulk_modulus"))
      throw std::invalid_argument(
          "run.mode = " + c.string("run.mode") +
          " needs liquid.cavity_bulk_modulus: without the liquid's bulk response the DEM's "
          "pressure is the grains' contacts alone and the capsule would close on the liquid "
          "(models.md section 7)");
  }
  // The grains' shape follows the dimension: a clear message before any service starts.
  if (r.mode != CouplingMode::kFemOnly) {
    const std::string shape = c.string("grains.shape");
    const bool three_d = shape == "spheroid" || shape == "sphere";
    if (c.string("geometry.dimension") == "axisymmetric" && !three_d)
      throw std::invalid_argument(
          "geometry.dimension = axisymmetric has 3D grains: grains.shape = " + shape +
          " is a plane-strain shape; allowed: spheroid, sphere");
    if (c.string("geometry.dimension") == "plane-strain" && three_d)
      throw std::invalid_argument("grains.shape = " + shape +
                                  " is a 3D grain: it needs geometry.dimension = axisymmetric "
                                  "(plane strain allows ellipse, disc)");
  }
  return r;
}

}  // namespace mushy::orchestrator
