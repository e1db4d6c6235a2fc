// Engine: save/restore in memory and the checkpoint (section "engine" of a state file).
#include <cmath>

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

}  // namespace

Engine::State Engine::save() const {
  if (cells_)
    throw std::invalid_argument(
        "save/restore of the liquid-cell state is not implemented: a billet run with liquid "
        "cells cannot be checkpointed yet");
  return {particles_, neighbours_, wall_, dies_, time_};
}

void Engine::restore(const State& s) {
  particles_ = s.particles;
  neighbours_ = s.neighbours;
  wall_ = s.wall;
  dies_ = s.dies;
  time_ = s.time;
}

namespace {
constexpr const char* kParticleFields[] = {
    "particles.x",     "particles.y",    "particles.angle",  "particles.vx",     "particles.vy",
    "particles.omega", "particles.fx",   "particles.fy",     "particles.torque", "particles.a",
    "particles.b",     "particles.mass", "particles.inertia"};
}  // namespace

void Engine::write_state(StateWriter& w) const {
  if (cells_)
    throw std::invalid_argument(
        "a state file of the liquid-cell state is not implemented: a run with liquid cells "
        "(liquid.model = cells / cells-volume) cannot be checkpointed to a file yet");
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
}

void Engine::read_state(const StateFile& file) {
  if (params_.liquid == LiquidKind::kCells || params_.liquid == LiquidKind::kCellsVolume)
    throw std::invalid_argument("state file '" + file.path() +
                                "': restoring a run with liquid cells (liquid.model = cells / "
                                "cells-volume) from a file is not implemented yet");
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
