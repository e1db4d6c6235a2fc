#include "dem_service/scenes/billet3d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/scenes/scene_parameters.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem3d {
namespace {

namespace lq = mushy::dem::liquid;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("billet3d: " + message);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

lq::Vec3 to_liquid(Vec3 v) {
  return {v.x, v.y, v.z};
}
Vec3 from_liquid(lq::Vec3 v) {
  return {v.x, v.y, v.z};
}

// Tetrahedra around one vertex of a Delaunay tetrahedralisation: about 27 in a random packing;
// the bound below takes 24 cells' springs as if all pushed the same way (they partly cancel).
constexpr double kCellsPerGrain = 24.0;

}  // namespace

void Billet3DParams::validate() const {
  require(engine.liquid == LiquidKind3D::kNone,
          "engine.liquid must be kNone: the billet applies the liquid's drag itself [6.5]");
  require(radius > 0.0 && height > 0.0, "radius = " + fmt(radius) + " m and height = " +
                                            fmt(height) + " m must both be positive");
  require(die_speed > 0.0, "die_speed = " + fmt(die_speed) + " m/s must be positive");
  require(final_reduction > 0.0 && final_reduction <= 0.9,
          "final_reduction = " + fmt(final_reduction) + " must be in (0, 0.9]");
  require(increments >= 1, "increments must be at least 1");
  require(update_interval >= 1, "update_interval must be at least 1 (DEM steps per update)");
  require(engine.count >= 4, "engine.count = " + std::to_string(engine.count) +
                                 ": the liquid cells need at least 4 grains");
  require(engine.aspect_ratio == 1.0, "engine.aspect_ratio = " + fmt(engine.aspect_ratio) +
                                          ": the billet is made of spheres (1)");
  liquid.validate();
  cells.validate();
}

Billet3DParams thesis_billet_3d(dem::liquid::PressureModel model, std::uint32_t count,
                                double solid_fraction) {
  Billet3DParams b;
  Engine3DParams& e = b.engine;
  e.count = count;
  e.solid_fraction = solid_fraction;
  e.aspect_ratio = 1.0;
  e.density = 7860.0;                   // 0.00786 g/mm³
  e.laws = {6.5e10, 1.5e10, 0.3, 0.3};  // 65 MN/mm, 15 MN/mm
  e.friction = 0.1;
  e.wall_friction = 0.25;
  e.mass_scaling = 1e8;
  e.safety = 0.3;
  e.liquid = LiquidKind3D::kNone;
  b.liquid.viscosity = 8.0e-3;  // 8 mPa s
  b.liquid.density = 6900.0;    // 0.0069 g/mm³
  b.liquid.model = model;
  const bool vc = model == dem::liquid::PressureModel::kVolumeConstancy;
  b.liquid.bulk_modulus = vc ? 1e10 : 0.0;
  b.liquid.global_bulk_modulus = vc ? 1e13 : 0.0;
  b.radius = 2e-3;
  b.height = 4e-3;
  b.die_speed = 0.1;
  b.final_reduction = 0.5;
  b.increments = 10;
  return b;
}

Billet3D::Billet3D(const Billet3DParams& params)
    : params_((params.validate(), params)), engine_(params.engine) {}

double Billet3D::bulk_stiffness_bound() const {
  const lq::LiquidParameters& lp = params_.liquid;
  if (lp.model != lq::PressureModel::kVolumeConstancy) return 0.0;
  const Particles3D& p = engine_.particles();
  const double r = p.size() ? *std::max_element(p.b.begin(), p.b.end()) : 0.0;
  // A face of area A ≈ 1.7 r² moved by δ changes a cell's liquid by A δ against the floored
  // reference f S (S ≈ 0.94 r³): k ≈ K A² / (f S) ≈ 3 K r / f per cell.
  double k = kCellsPerGrain * 3.0 * lp.bulk_modulus * r / lp.min_reference_fraction;
  // The billet-wide term is a rank-one spring K_g g gᵀ / L0, g_i the vector area through which
  // grain i's motion changes the liquid (at most π r², a hemisphere's): its largest eigenvalue
  // is at most K_g N π² r⁴ / L0.
  const double l0 = cells_ ? cells_->totals().liquid_volume0 : 0.0;
  if (lp.global_bulk_modulus > 0.0 && l0 > 0.0) {
    const double a = std::numbers::pi * r * r;
    k += lp.global_bulk_modulus * static_cast<double>(p.size()) * a * a / l0;
  }
  return k;
}

PackingResult3D Billet3D::pack(const ProgressFn& progress) {
  if (packed_) throw std::logic_error("billet3d: pack() was already called");
  const PackingResult3D result = engine_.pack_cylinder(params_.radius, params_.height, progress);
  start_billet();
  return result;
}

void Billet3D::pack_from(const Particles3D& packed) {
  if (packed_) throw std::logic_error("billet3d: pack() was already called");
  engine_.place(packed);  // the time step from this billet's engine parameters
  Particles3D& g = engine_.particles();
  for (auto* f : {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz}) std::fill(f->begin(), f->end(), 0.0);
  start_billet();
}

void Billet3D::start_billet() {
  // The billet stands free between the dies: the packing's side wall goes.
  engine_.clear_walls();
  engine_.set_dies(0.0, params_.height);
  engine_.rebuild_neighbours();  // the lists still name the side wall
  for (std::uint64_t done = 0; done < params_.settle_steps;) {
    const std::uint64_t n =
        std::min<std::uint64_t>(params_.engine.quench_interval, params_.settle_steps - done);
    engine_.run(n);
    done += n;
    Particles3D& g = engine_.particles();
    for (auto* f : {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz}) std::fill(f->begin(), f->end(), 0.0);
  }

  lq::LiquidParameters lp = params_.liquid;
  // The cells get the time elapsed since their last update. Per step (pressure_time = 0) with
  // an update every k DEM steps: k of the thesis's steps, so the same per DEM step as k = 1.
  if (lp.pressure_time == 0.0 && params_.update_interval > 1)
    lp.pressure_time = engine_.time_step();
  cells_.emplace(lp, params_.cells);
  packed_ = true;
  const Particles3D& p = engine_.particles();
  pressure_force_.assign(p.size(), Vec3{});
  const auto t0 = Clock::now();
  update_cells(p, engine_.time_step());  // reference volumes of the packed billet

  // The bulk response is one more spring per grain (the billet-wide part known once the
  // cells hold L0): the step must stay below the critical one of contact plus bulk springs.
  const double k_contact =
      std::max(params_.engine.laws.normal_stiffness, params_.engine.laws.tangential_stiffness);
  const double s = engine_.time_step() / engine_.critical_time_step();
  const double k_bulk = bulk_stiffness_bound();
  if (s * s * (1.0 + k_bulk / k_contact) > 1.0) {
    std::ostringstream m;
    m << "billet3d: liquid.bulk_modulus = " << params_.liquid.bulk_modulus
      << " Pa and liquid.global_bulk_modulus = " << params_.liquid.global_bulk_modulus
      << " Pa make the cells' bulk spring (up to " << k_bulk << " N/m per grain) too stiff for "
      << "the time step (" << s << " x the contacts' critical step, spring " << k_contact
      << " N/m): lower both by a factor above " << k_bulk / ((1.0 / (s * s) - 1.0) * k_contact)
      << " or lower time.safety";
    throw std::invalid_argument(m.str());
  }

  since_update_ = 0;
  elapsed_ = 0.0;
  engine_.set_external_load(
      [this](Particles3D& grains, double, double dt) { return liquid_load(grains, dt); });
  history_.push_back(record(nullptr, seconds_since(t0)));
}

void Billet3D::update_cells(const Particles3D& p, double dt) {
  const std::size_t n = p.size();
  xyz_.resize(3 * n);
  vxyz_.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    xyz_[3 * i] = p.x[i];
    xyz_[3 * i + 1] = p.y[i];
    xyz_[3 * i + 2] = p.z[i];
    vxyz_[3 * i] = p.vx[i];
    vxyz_[3 * i + 1] = p.vy[i];
    vxyz_[3 * i + 2] = p.vz[i];
  }
  cells_->update_xyz(xyz_, p.b, vxyz_, dt);
  for (const double pressure : cells_->cells().pressure)
    if (!std::isfinite(pressure)) {
      std::ostringstream m;
      m << "a liquid cell's pressure is not finite at t = " << engine_.time()
        << " s: the liquid response is too stiff for the time step (liquid.bulk_modulus, "
           "update_interval)";
      throw NumericalError(m.str());
    }
  const auto& f = cells_->loads().pressure_force;
  for (std::size_t i = 0; i < n; ++i) pressure_force_[i] = from_liquid(f[i]);  // [6.7]
  const lq::TopologyStats& st = cells_->stats();
  triangulation_s_ += st.triangulation_seconds;
  pressure_s_ += st.geometry_seconds + st.pressure_seconds;
  ++updates_;
  rebuilds_ += st.rebuilt ? 1 : 0;
  flips_ += st.flips;
  relocated_ += st.relocated;
}

const std::vector<lq::Vec3>& Billet3D::cell_velocity(const Particles3D& p) {
  centres_.resize(p.size());
  velocities_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    centres_[i] = to_liquid(p.position(i));
    velocities_[i] = to_liquid(p.velocity(i));
  }
  return cell_flow_.compute(cells_->cells(), centres_, velocities_);
}

double Billet3D::liquid_load(Particles3D& p, double dt) {
  const auto t0 = Clock::now();
  elapsed_ += dt;
  if (++since_update_ >= params_.update_interval) {
    update_cells(p, elapsed_);
    since_update_ = 0;
    elapsed_ = 0.0;
  }
  const lq::LiquidParameters& lp = cells_->parameters();
  const std::vector<lq::Vec3>* u = params_.liquid_follows_cells ? &cell_velocity(p) : nullptr;
  double power = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 v = p.velocity(i);
    // [6.5] on the velocity relative to the liquid: moving with the cells, or at rest.
    const lq::Vec3 relative = u ? to_liquid(v) - (*u)[i] : to_liquid(v);
    const Vec3 drag = from_liquid(lq::drag_force_3d(lp, p.b[i], relative));  // [6.5]
    p.add_force(i, pressure_force_[i] + drag);
    power -= dot(drag, v);
    if (params_.viscous_moment) {
      const Vec3 w = p.omega(i);
      const Vec3 m = from_liquid(lq::viscous_moment_3d(lp, p.b[i], to_liquid(w)));  // [6.6]
      p.add_torque(i, m);
      power -= dot(m, w);
    }
  }
  hook_s_ += seconds_since(t0);
  return power;
}

const BilletRecord3D& Billet3D::advance_to(double reduction) {
  if (!packed_) throw std::logic_error("billet3d: call pack() before advancing the dies");
  const double h0 = params_.height;
  const double upper = engine_.dies().upper();
  const double target = h0 * (1.0 - reduction);
  if (!(reduction < 1.0 && target < upper))
    throw std::invalid_argument("billet3d: the reduction " + fmt(reduction) +
                                " must exceed the current one (" + fmt(1.0 - upper / h0) +
                                ") and stay below 1");
  updates_ = rebuilds_ = flips_ = relocated_ = 0;
  triangulation_s_ = pressure_s_ = hook_s_ = 0.0;
  const auto t0 = Clock::now();
  const IncrementStats3D stats =
      engine_.advance_dies(engine_.dies().lower(), target, (upper - target) / params_.die_speed);
  history_.push_back(record(&stats, seconds_since(t0)));
  return history_.back();
}

const std::vector<BilletRecord3D>& Billet3D::upset(const ProgressFn& progress) {
  if (!packed_) pack(progress);
  const std::uint32_t n = params_.increments;
  for (std::uint32_t k = 1; k <= n; ++k) {
    advance_to(params_.final_reduction * k / n);
    if (progress) progress("upsetting", static_cast<double>(k) / n);
  }
  return history_;
}

BilletRecord3D Billet3D::record(const IncrementStats3D* stats, double seconds) const {
  BilletRecord3D r;
  const double h0 = params_.height;
  r.gap = engine_.dies().upper() - engine_.dies().lower();
  r.reduction = 1.0 - r.gap / h0;
  r.updates = updates_;
  r.rebuilds = rebuilds_;
  r.flips = flips_;
  r.relocated = relocated_;
  const auto& mesh = cells_->cells();
  const lq::LiquidTotals& tot = cells_->totals();
  r.cells = tot.cells;
  r.liquid_cells = tot.active();
  r.interior = tot.interior;
  r.free_surface = tot.free_surface;
  r.removed = tot.holes + tot.exterior;
  r.billet_volume = tot.billet_volume;
  r.liquid_volume = tot.liquid_volume;
  r.reference_volume = tot.reference_volume;
  r.global_pressure = tot.global_pressure;
  r.cavitated = tot.cavitated;
  const Particles3D& p = engine_.particles();
  std::vector<char> wetted(p.size(), 0);
  double weighted = 0.0, weight = 0.0;
  r.min_pressure = r.max_pressure = 0.0;
  bool first = true;
  const double p_atm = cells_->parameters().atmospheric_pressure;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    const double size = mesh.shape[c].size;
    r.hull_volume += size;
    if (!lq::is_active(mesh.status[c])) continue;
    for (int g : mesh.vertices[c]) wetted[g] = 1;
    if (mesh.status[c] != lq::CellStatus::kInterior) continue;
    const double gauge = mesh.pressure[c] - p_atm;
    weighted += gauge * size;
    r.interior_volume += size;
    weight += size;
    r.min_pressure = first ? gauge : std::min(r.min_pressure, gauge);
    r.max_pressure = first ? gauge : std::max(r.max_pressure, gauge);
    first = false;
  }
  r.mean_pressure = weight > 0.0 ? weighted / weight : 0.0;
  r.detached = static_cast<std::size_t>(std::count(wetted.begin(), wetted.end(), 0));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (wetted[i]) r.grain_volume += 4.0 / 3.0 * std::numbers::pi * std::pow(p.b[i], 3);
  r.material_volume = r.grain_volume + r.liquid_volume;
  for (std::size_t i = 0; i < p.size(); ++i)
    r.max_speed = std::max(r.max_speed, norm(p.velocity(i)));
  if (stats) {
    r.steps = stats->steps;
    r.die_force = stats->mean_die_force;
    r.max_overlap = stats->max_overlap;
  } else {
    r.max_overlap = engine_.measure().max_overlap;
  }
  r.triangulation_seconds = triangulation_s_;
  r.pressure_seconds = pressure_s_;
  r.coupling_seconds = std::max(0.0, hook_s_ - triangulation_s_ - pressure_s_);
  r.total_seconds = seconds;
  r.rest_seconds = std::max(0.0, seconds - triangulation_s_ - pressure_s_ - r.coupling_seconds);
  return r;
}

namespace {
constexpr const char* kBilletSection = "billet3d";
}  // namespace

// The liquid's keys of the case (the engine's are checked by its own section).
dem::StateParameters Billet3D::cell_parameters() const {
  dem::StateParameters out;
  for (auto& [key, value] : dem::billet3d_parameters(params_, 0, 0, 1.0))
    if (key.rfind("liquid.", 0) == 0) out.emplace_back(key, value);
  return out;
}

void Billet3D::write_state(dem::StateWriter& w) const {
  if (!packed_) throw std::invalid_argument("billet3d: nothing to checkpoint before pack()");
  engine_.write_state(w);
  w.begin_section(kBilletSection);
  w.put_parameters(cell_parameters());
  w.put_f64(cells_->parameters().pressure_time);
  w.put_u64(since_update_);
  w.put_f64(elapsed_);
  std::vector<double> f;
  for (const Vec3& x : pressure_force_) f.insert(f.end(), {x.x, x.y, x.z});
  w.put_doubles(f);
  for (const std::uint64_t k : {updates_, rebuilds_, flips_, relocated_}) w.put_u64(k);
  cells_->write_state(w);
  w.end_section();
}

void Billet3D::read_state(const dem::StateFile& file) {
  if (!file.has(kBilletSection))
    throw std::invalid_argument("state file '" + file.path() +
                                "' holds no 3D billet with liquid cells (section " +
                                kBilletSection + "): resume with the case that wrote it");
  dem::StateReader r = file.section(kBilletSection);
  r.expect_parameters(cell_parameters());
  lq::LiquidParameters lp = params_.liquid;
  const double pressure_time = r.get_f64("pressure_time");
  if (lp.pressure_time == 0.0 && params_.update_interval > 1) lp.pressure_time = pressure_time;
  if (lp.pressure_time != pressure_time) r.fail("pressure_time: not this case's");
  const std::uint64_t since = r.get_u64("since_update");
  const double elapsed = r.get_f64("elapsed");
  const std::size_t n = params_.engine.count;
  const std::vector<double> f = r.get_doubles("pressure_force", 3 * n);
  std::uint64_t counters[4];
  for (std::uint64_t& k : counters) k = r.get_u64("increment counters");
  lq::LiquidCells3D cells(lp, params_.cells);
  cells.read_state(r);
  r.expect_end();
  engine_.read_state(file);  // leaves the engine as it was when it throws
  cells_.emplace(std::move(cells));
  since_update_ = since;
  elapsed_ = elapsed;
  pressure_force_.resize(n);
  for (std::size_t i = 0; i < n; ++i) pressure_force_[i] = {f[3 * i], f[3 * i + 1], f[3 * i + 2]};
  updates_ = counters[0];
  rebuilds_ = counters[1];
  flips_ = counters[2];
  relocated_ = counters[3];
  if (!packed_)
    engine_.set_external_load(
        [this](Particles3D& grains, double, double dt) { return liquid_load(grains, dt); });
  packed_ = true;
}

std::string Billet3D::save() const {
  dem::StateWriter w;
  write_state(w);
  return w.bytes();
}

void Billet3D::restore(const std::string& bytes) {
  read_state(dem::StateFile::parse(bytes, "the saved state"));
}

}  // namespace mushy::dem3d
