#include "orchestrator/setup/case_setup.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "orchestrator/setup/wire_fields.h"
#include "proto/enum_names.h"
#include "support/case_schema.h"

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

namespace pb = google::protobuf;

std::logic_error cannot_send(const KeySpec& k, const WireTarget& t, const pb::FieldDescriptor& f) {
  return std::logic_error("case setup: " + k.full_name() + " (" + k.kind_name() +
                          ") cannot be sent to " + t.field + " (" + f.type_name() + ")");
}

void set_integer(pb::Message& m, const pb::FieldDescriptor& f, std::int64_t v, const KeySpec& k,
                 const WireTarget& t) {
  // The schema's ranges keep every integer key inside the field's type.
  const auto* r = m.GetReflection();
  switch (f.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return r->SetUInt32(&m, &f, static_cast<std::uint32_t>(v));
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return r->SetUInt64(&m, &f, static_cast<std::uint64_t>(v));
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return r->SetInt32(&m, &f, static_cast<std::int32_t>(v));
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return r->SetInt64(&m, &f, v);
    default:
      throw cannot_send(k, t, f);
  }
}

// One declared key's value onto its target field: SI numbers, integers, the contract's enum
// value of the same name (proto/enum_names.h), booleans and strings as they are.
void send(const Case& c, const KeySpec& k, const WireTarget& t, pb::Message& root) {
  const auto [m, f] = mutable_field_at(root, t.field);
  const auto* r = m->GetReflection();
  const std::string key = k.full_name();
  const auto expect = [&](pb::FieldDescriptor::CppType type) {
    if (f->cpp_type() != type) throw cannot_send(k, t, *f);
  };
  switch (k.kind) {
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
      expect(pb::FieldDescriptor::CPPTYPE_DOUBLE);
      return r->SetDouble(m, f, c.quantity(key));
    case KeyKind::kNumber:
      expect(pb::FieldDescriptor::CPPTYPE_DOUBLE);
      return r->SetDouble(m, f, c.number(key));
    case KeyKind::kInteger:
      return set_integer(*m, *f, c.integer(key), k, t);
    case KeyKind::kIntegerList:
      return set_integer(*m, *f, c.integer_list(key).at(static_cast<std::size_t>(t.element)), k, t);
    case KeyKind::kEnum: {
      // fem.backend stays text on the wire: it names the backend's executable.
      if (f->cpp_type() == pb::FieldDescriptor::CPPTYPE_STRING)
        return r->SetString(m, f, c.string(key));
      expect(pb::FieldDescriptor::CPPTYPE_ENUM);
      const auto* v = contract::value_of(*f->enum_type(), c.string(key));
      if (!v)
        throw std::logic_error("case setup: " + key + " = '" + c.string(key) + "' is no value of " +
                               f->enum_type()->full_name() + " (schema and contract disagree)");
      return r->SetEnum(m, f, v);
    }
    case KeyKind::kBool:
      expect(pb::FieldDescriptor::CPPTYPE_BOOL);
      return r->SetBool(m, f, c.boolean(key));
    case KeyKind::kString:
      expect(pb::FieldDescriptor::CPPTYPE_STRING);
      return r->SetString(m, f, c.string(key));
    case KeyKind::kPercentList:
      throw cannot_send(k, t, *f);
  }
}

// Every declared key sent to `setup`, except those filled by a hook; unset optional keys leave
// their (optional) field unset.
void send_declared_keys(const Case& c, WireSetup setup, pb::Message& s) {
  for (const KeySpec& k : case_schema()) {
    if (!c.has(k.full_name())) continue;
    for (const WireTarget& t : k.wire) {
      if (t.setup == setup && !t.hook) send(c, k, t, s);
    }
  }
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
  if (c.has(service + ".keys")) {
    if (!l.endpoint)
      throw std::invalid_argument(service + ".keys is for a service at " + service +
                                  ".endpoint; a service the run starts gets keys of its own");
    l.keys = c.string(service + ".keys");
  }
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
  send_declared_keys(c, WireSetup::kFem, s);
  return s;
}

v1::DemSetup make_dem_setup(const Case& c) {
  v1::DemSetup s;
  send_declared_keys(c, WireSetup::kDem, s);
  // The hooks: keys whose wire value is computed (their declarations name the target).
  // Without a capsule the grains are a billet between flat dies.
  s.set_scene(to_coupling_mode(c.string("run.mode")) == CouplingMode::kNone ? v1::SCENE_BILLET
                                                                            : v1::SCENE_CAPSULE);
  // An approximation knob: the springs softened together, so K_t/K_n stays the material's.
  if (const double f = c.number("contact.stiffness_scaling"); f != 1.0) {
    auto* contact = s.mutable_contact();
    contact->set_normal_stiffness(contact->normal_stiffness() * f);
    contact->set_tangential_stiffness(contact->tangential_stiffness() * f);
  }
  // auto: unset, the scene decides (on for the billet, off in a capsule).
  if (const std::string m = c.string("liquid.viscous_moment"); m != "auto")
    s.mutable_liquid()->set_drag_moment_coefficient(m == "on" ? 8.0 * std::numbers::pi
                                                              : 0.0);  // [6.6]
  return s;
}

namespace {

// A grid of more cells than grains has empty cells by construction and only makes
// results.h5 and summary.txt large (issue 17: [1000, 1000] on 40 grains wrote 320 MB): the
// schema's range per side stays, the product is bounded by the grain count here.
void check_metrics_grid(const Case& c) {
  if (to_coupling_mode(c.string("run.mode")) == CouplingMode::kFemOnly) return;
  const auto grid = c.integer_list("metrics.grid");
  const std::int64_t grains = c.integer("grains.count");
  // The default grid [4, 4] stays allowed for any grain count.
  constexpr std::int64_t kDefaultCells = 16;
  if (grid.size() != 2 || grid[0] * grid[1] <= std::max(grains, kDefaultCells)) return;
  throw std::invalid_argument(
      "metrics.grid = [" + std::to_string(grid[0]) + ", " + std::to_string(grid[1]) + "] has " +
      std::to_string(grid[0] * grid[1]) + " cells, more than the " + std::to_string(grains) +
      " grains (grains.count): at most " + std::to_string(std::max(grains, kDefaultCells)) +
      " cells (nx x ny <= grains.count, or the default 16), or more grains");
}

}  // namespace

RunSettings make_run_settings(const Case& c) {
  check_metrics_grid(c);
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
  cp.pressure_abs_tolerance = c.quantity("coupling.pressure_abs_tolerance");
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
