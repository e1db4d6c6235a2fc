// Engine: save/restore in memory and the checkpoint (section "engine" of a state file, and
// "liquid_cells" with liquid.model = cells / cells-volume).
#include <cmath>
#include <numbers>

#include "dem_service/common/checkpoint_clock.h"
#include "dem_service/common/law_parameters.h"
#include "dem_service/common/param_text.h"
#include "dem_service/engine2d/engine.h"

namespace mushy::dem {
namespace {

// The parameters a run's continuation depends on, by their case-file keys. A checkpoint
// restored into an engine with other values would not continue the run that wrote it. The
// packing's parameters and the seed are not here: a restored engine does not pack.
std::vector<std::pair<std::string, std::string>> physics_of(const EngineParams& p) {
  static constexpr const char* kLiquid[] = {"none", "drag", "cells", "cells-volume"};
  dem::StateParameters out = {
      {"scene", p.scene == SceneKind::kBillet ? "billet" : "capsule"},
      {"grains.shape", p.shape == GrainShape::kDisc ? "disc" : "ellipse"},
      {"grains.count", std::to_string(p.count)},
      {"grains.aspect_ratio", param_text(p.aspect_ratio)},
      {"grains.density", param_text(p.density)},
      {"geometry.thickness", param_text(p.thickness)},
      {"contact.method",
       p.method == PairMethod::kPerramWertheim ? "perram-wertheim" : "common-normal"},
      {"contact.max_iterations", std::to_string(p.geometry.max_iterations)},
      {"contact.tolerance", param_text(p.geometry.tolerance)},
      {"contact.secant_acceleration", p.geometry.secant_acceleration ? "true" : "false"},
  };
  add_law_parameters(p, out);
  out.insert(out.end(), {
                            {"liquid.model", kLiquid[static_cast<int>(p.liquid)]},
                            {"liquid.density", param_text(p.liquid_density)},
                            {"liquid.viscosity", param_text(p.liquid_viscosity)},
                            {"liquid.reynolds_limit", param_text(p.reynolds_limit)},
                            {"time.safety", param_text(p.safety)},
                            {"time.time_step", p.time_step ? param_text(*p.time_step) : "unset"},
                            {"time.mass_scaling", param_text(p.mass_scaling)},
                            {"time.time_scaling", param_text(p.time_scaling)},
                            {"time.neighbour_skin", param_text(p.neighbour_skin)},
                            {"time.max_overlap", param_text(p.max_overlap)},
                        });
  return out;
}

// The liquid cells' own parameters (beyond liquid.model and the liquid, in physics_of).
dem::StateParameters cell_physics_of(const EngineParams& p) {
  constexpr double kDegree = 180.0 / std::numbers::pi;
  return {
      {"liquid.flow", liquid_flow_text(p.liquid_flow)},
      {"liquid.bulk_modulus", param_text(p.bulk_modulus)},
      {"liquid.min_angle", param_text(p.min_angle / kDegree)},
      {"liquid.max_angle", param_text(p.max_angle / kDegree)},
      {"liquid.free_surface", p.alpha_shape_surface ? "alpha-shape" : "flood-fill"},
      {"liquid.alpha_radius_factor", param_text(p.alpha_radius_factor)},
      {"liquid.atmospheric_pressure", param_text(p.atmospheric_pressure)},
      {"liquid.pressure_time", param_text(p.pressure_time)},
  };
}

constexpr const char* kCellsSection = "liquid_cells";

}  // namespace

Engine::State Engine::save() const {
  State s{particles_, neighbours_, wall_, dies_, time_, nullptr};
  if (cells_) {  // as in a state file: CGAL's triangulation is not copied but laid out again
    StateWriter w;
    write_cells(w);
    s.cells = std::make_shared<const std::string>(w.bytes());
  }
  return s;
}

void Engine::restore(const State& s) {
  if (s.cells && !uses_cells())
    throw std::logic_error("Engine::restore: a state with liquid cells into a run without");
  // Before the packing's end there are no cells to restore.
  cells_ = s.cells ? read_cells(StateFile::parse(*s.cells, "the saved state")) : nullptr;
  particles_ = s.particles;
  neighbours_ = s.neighbours;
  wall_ = s.wall;
  dies_ = s.dies;
  time_ = s.time;
}

void Engine::write_cells(StateWriter& w) const {
  w.begin_section(kCellsSection);
  w.put_parameters(cell_physics_of(params_));
  cells_->write_state(w);
  w.end_section();
}

bool Engine::uses_cells() const {
  return params_.liquid == LiquidKind::kCells || params_.liquid == LiquidKind::kCellsVolume;
}

std::unique_ptr<liquid::LiquidCells2D> Engine::read_cells(const StateFile& file) const {
  if (!file.has(kCellsSection))
    throw std::invalid_argument("state file '" + file.path() + "' has no liquid cells (section " +
                                kCellsSection +
                                "), but this run has liquid.model = cells / cells-volume");
  StateReader r = file.section(kCellsSection);
  r.expect_parameters(cell_physics_of(params_));
  auto cells = std::make_unique<liquid::LiquidCells2D>(liquid_parameters());
  cells->read_state(r);
  r.expect_end();
  return cells;
}

namespace {
constexpr const char* kParticleFields[] = {
    "particles.x",     "particles.y",    "particles.angle",  "particles.vx",     "particles.vy",
    "particles.omega", "particles.fx",   "particles.fy",     "particles.torque", "particles.a",
    "particles.b",     "particles.mass", "particles.inertia"};
}  // namespace

void Engine::write_state(StateWriter& w) const {
  w.begin_section("engine");
  w.put_parameters(physics_of(params_));
  for (const auto* f : particles_.fields()) w.put_doubles(*f);
  wall_.write(w);
  dies_.write(w);
  neighbours_.write(w);  // after the walls: its reader checks features against their sizes
  w.put_bool(polygon_active_);
  w.put_f64(time_);
  w.put_f64(dt_);
  w.put_f64(dt_critical_);
  w.put_f64(r_);
  w.end_section();
  if (cells_) write_cells(w);
}

void Engine::read_state(const StateFile& file) {
  StateReader r = file.section("engine");
  r.expect_parameters(physics_of(params_));
  // Everything into locals first: a failed read leaves the engine as it was.
  Particles p;
  {
    std::size_t k = 0;
    for (auto* f : p.fields()) *f = r.get_doubles(kParticleFields[k++], params_.count);
  }
  WallPolygon wall;
  wall.read(r);
  DiePlanes dies;
  dies.read(r);
  NeighbourList neighbours;
  neighbours.read(r, params_.count, wall.size(), dies.size());
  const bool polygon_active = r.get_bool("polygon_active");
  const double time = r.get_f64("time"), dt = r.get_f64("time_step"),
               dt_critical = r.get_f64("critical_time_step"), r_min = r.get_f64("minor_semi_axis");
  r.expect_end();
  check_clock(r, {time, dt, dt_critical, r_min, std::nullopt});
  std::unique_ptr<liquid::LiquidCells2D> cells;
  if (uses_cells()) {
    cells = read_cells(file);
  } else if (file.has(kCellsSection)) {
    r.fail(std::string("the file holds liquid cells (section ") + kCellsSection +
           "), this run has none");
  }
  cells_ = std::move(cells);
  particles_ = std::move(p);
  neighbours_ = std::move(neighbours);
  wall_ = std::move(wall);
  dies_ = std::move(dies);
  polygon_active_ = polygon_active;
  time_ = time;
  dt_ = dt;
  dt_critical_ = dt_critical;
  r_ = r_min;
  full_a_ = particles_.a;
  full_b_ = particles_.b;
  method_ = params_.method;
}

void Engine::save_file(const std::string& path) const {
  StateWriter w;
  write_state(w);
  w.write_file(path);
}

void Engine::restore_file(const std::string& path) {
  read_state(StateFile::read(path));
}

}  // namespace mushy::dem
