#pragma once
// Engine3D (template definitions, see engine3d_impl.h): save/restore and the checkpoint.
#include "dem_service/common/checkpoint_clock.h"
#include "dem_service/engine3d/engine3d_setup_impl.h"

namespace mushy::dem3d {

// ---------------------------------------------------------------- state

template <class Kernel>
typename Engine3D<Kernel>::State Engine3D<Kernel>::save() const {
  return {particles_, neighbours_, dies_, profile_, time_, steps_, dissipated_};
}

template <class Kernel>
void Engine3D<Kernel>::restore(const State& s) {
  particles_ = s.particles;
  neighbours_ = s.neighbours;
  dies_ = s.dies;
  profile_ = s.profile;
  time_ = s.time;
  steps_ = s.steps;
  dissipated_ = s.dissipated;
}

namespace internal {
inline void put_counters(dem::StateWriter& w, const GeometryCounters3D& g) {
  for (const std::uint64_t v : {g.evaluations, g.failures, g.fallback_failures, g.wall_failures})
    w.put_u64(v);
}
inline GeometryCounters3D get_counters(dem::StateReader& r) {
  GeometryCounters3D g;
  g.evaluations = r.get_u64("geometry.evaluations");
  g.failures = r.get_u64("geometry.failures");
  g.fallback_failures = r.get_u64("geometry.fallback_failures");
  g.wall_failures = r.get_u64("geometry.wall_failures");
  return g;
}
// Particles3D::fields() order, for the messages of a failed read.
inline constexpr const char* kParticleFields3D[] = {
    "particles.x",  "particles.y",    "particles.z",      "particles.qw",    "particles.qx",
    "particles.qy", "particles.qz",   "particles.vx",     "particles.vy",    "particles.vz",
    "particles.wx", "particles.wy",   "particles.wz",     "particles.fx",    "particles.fy",
    "particles.fz", "particles.tx",   "particles.ty",     "particles.tz",    "particles.a",
    "particles.b",  "particles.mass", "particles.i_axis", "particles.i_perp"};
}  // namespace internal

template <class Kernel>
void Engine3D<Kernel>::write_state(dem::StateWriter& w) const {
  if (particles_.size() == 0)
    throw std::invalid_argument(
        "write_state: the engine has no grains yet (place() or pack_cylinder() first)");
  w.begin_section("engine3d");
  w.put_parameters(state_parameters_3d(params_, Kernel::name));
  // The state file takes std::vector<double>: a copy per field (not a hot path).
  const auto put = [&w](const GrainField& f) { w.put_doubles({f.begin(), f.end()}); };
  for (const auto* f : const_cast<Particles3D&>(particles_).fields()) put(*f);
  put(full_a_);
  put(full_b_);
  dies_.write(w);
  profile_.write(w);
  neighbours_.write(w);  // after the walls: its reader checks features against their sizes
  w.put_f64(time_);
  w.put_u64(steps_);
  w.put_f64(dissipated_);
  w.put_f64(dt_);
  w.put_f64(dt_critical_);
  w.put_f64(r_min_);
  internal::put_counters(w, geometry_);
  w.end_section();
}

template <class Kernel>
void Engine3D<Kernel>::read_state(const dem::StateFile& file) {
  dem::StateReader r = file.section("engine3d");
  r.expect_parameters(state_parameters_3d(params_, Kernel::name));
  // Everything into locals first: a failed read leaves the engine as it was.
  Particles3D p;
  {
    std::size_t k = 0;
    std::optional<std::size_t> n;
    for (auto* f : p.fields()) {
      const std::vector<double> v = r.get_doubles(internal::kParticleFields3D[k++], n);
      f->assign(v.begin(), v.end());
      n = f->size();
    }
  }
  const std::size_t n = p.size();
  if (n == 0) r.fail("particles.x is empty: a checkpoint holds at least one grain");
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.a[i] > 0.0 && p.b[i] > 0.0 && p.mass[i] > 0.0 && p.i_axis[i] > 0.0 &&
          p.i_perp[i] > 0.0))
      r.fail("grain " + std::to_string(i) +
             " has a non-positive semi-axis, mass or inertia: the file is not a valid state");
  const std::vector<double> a = r.get_doubles("full_a", n), b = r.get_doubles("full_b", n);
  GrainField full_a(a.begin(), a.end()), full_b(b.begin(), b.end());
  DiePlanes3D dies;
  dies.read(r);
  RevolvedProfile profile;
  profile.read(r);
  NeighbourList3D neighbours;
  neighbours.read(r, n, dies.size(), profile.segments(), profile.nodes());
  const double time = r.get_f64("time");
  const std::uint64_t steps = r.get_u64("step_count");
  const double dissipated = r.get_f64("dissipated"), dt = r.get_f64("time_step"),
               dt_critical = r.get_f64("critical_time_step"), r_min = r.get_f64("minor_semi_axis");
  const GeometryCounters3D geometry = internal::get_counters(r);
  r.expect_end();
  dem::check_clock(r, {time, dt, dt_critical, r_min, dissipated});
  // Commit: moves and copies of plain values only.
  particles_ = std::move(p);
  full_a_ = std::move(full_a);
  full_b_ = std::move(full_b);
  dies_ = std::move(dies);
  profile_ = std::move(profile);
  neighbours_ = std::move(neighbours);
  time_ = time;
  steps_ = steps;
  dissipated_ = dissipated;
  dt_ = dt;
  dt_critical_ = dt_critical;
  r_min_ = r_min;
  geometry_ = geometry;
}

template <class Kernel>
void Engine3D<Kernel>::save_file(const std::string& path) const {
  dem::StateWriter w;
  write_state(w);
  w.write_file(path);
}

template <class Kernel>
void Engine3D<Kernel>::restore_file(const std::string& path) {
  read_state(dem::StateFile::read(path));
}

}  // namespace mushy::dem3d
