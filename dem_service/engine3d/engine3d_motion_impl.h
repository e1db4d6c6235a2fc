#pragma once
// Engine3D (template definitions, see engine3d_impl.h): one step (forces, integration) and
// the runs of steps an advance is made of.
#include "dem_service/common/step_budget.h"
#include "dem_service/engine3d/engine3d_setup_impl.h"
#include "dem_service/engine3d/sphere_integrator.h"

namespace mushy::dem3d {

template <class Kernel>
void Engine3D<Kernel>::integrate(double dt, StepTotals& t) {
  const auto t0 = internal::Clock::now();
  Particles3D& p = particles_;
  if constexpr (requires { Kernel::kIsotropic; }) {
    // The same arithmetic in a loop the compiler vectorises (sphere_integrator.h).
    pool_->parallel_for(
        p.size(), kIntegratePerThread3D,
        [&](std::size_t b, std::size_t e, unsigned) { integrate_spheres_fast(p, dt, b, e); });
    t.timings.integrate += internal::seconds_since(t0);
    return;
  }
  pool_->parallel_for(p.size(), kIntegratePerThread3D, [&](std::size_t b, std::size_t e, unsigned) {
    for (std::size_t i = b; i < e; ++i) {
      // Symplectic Euler: velocities from the step's loads, then positions with the new ones.
      const double inv_m = dt / p.mass[i];
      p.vx[i] += p.fx[i] * inv_m;
      p.vy[i] += p.fy[i] * inv_m;
      p.vz[i] += p.fz[i] * inv_m;
      p.x[i] += p.vx[i] * dt;
      p.y[i] += p.vy[i] * dt;
      p.z[i] += p.vz[i] * dt;
      Quaternion q = p.orientation(i);
      Vec3 w = p.omega(i);
      rotate_rigid_body(q, w, p.torque(i), p.inertia(i), dt);
      p.set_orientation(i, q);
      p.set_omega(i, w);
    }
  });
  t.timings.integrate += internal::seconds_since(t0);
}

template <class Kernel>
template <class Model>
void Engine3D<Kernel>::step(const Model& model, double dt, StepTotals& t, bool check_overlap) {
  auto t0 = internal::Clock::now();
  time_ += dt;
  ++steps_;
  profile_.move_to(time_);
  dies_.move_to(time_);
  const double moved = std::max(profile_.empty() ? 0.0 : profile_.displacement_since_mark(),
                                dies_.empty() ? 0.0 : dies_.displacement_since_mark());
  if (neighbours_.needs_rebuild(particles_, moved)) rebuild_neighbours();
  particles_.clear_loads();
  t.timings.neighbour += internal::seconds_since(t0);
  t.die_force = t.wall_force = t.profile_force = t.dissipation = 0.0;
  forces(model, dt, t, check_overlap);
  liquid_and_body_forces(t);
  if (external_load_) {
    const auto t1 = internal::Clock::now();
    t.dissipation += external_load_(particles_, time_, dt);
    t.timings.liquid += internal::seconds_since(t1);
  }
  integrate(dt, t);
  dissipated_ += t.dissipation * dt;
}

template <class Kernel>
void Engine3D<Kernel>::rebuild_neighbours() {
  neighbours_.build(particles_, profile_ptr(), dies_, params_.neighbour_skin * r_min_);
  profile_.mark();
  dies_.mark();
}

template <class Kernel>
void Engine3D<Kernel>::check_finite(const char* where) const {
  const Particles3D& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i] + p.y[i] + p.z[i] + p.vx[i] + p.vy[i] + p.vz[i] + p.wx[i] + p.wy[i] +
                       p.wz[i] + p.qw[i] + p.qx[i] + p.qy[i] + p.qz[i])) {
      std::ostringstream m;
      m << "grain " << i << " has a non-finite state (NaN or infinity) " << where << " at step "
        << steps_ << ", t = " << time_ << " s";
      throw NumericalError(m.str());
    }
}

// ---------------------------------------------------------------- motion

template <class Kernel>
IncrementStats3D Engine3D<Kernel>::advance_dies(double lower, double upper, double duration) {
  return advance(std::pair{lower, upper}, nullptr, duration);
}

template <class Kernel>
IncrementStats3D Engine3D<Kernel>::advance_profile(const std::vector<Vec2>& target,
                                                   double duration) {
  return advance(std::nullopt, &target, duration);
}

template <class Kernel>
IncrementStats3D Engine3D<Kernel>::advance(std::optional<std::pair<double, double>> dies,
                                           const std::vector<Vec2>* profile, double duration) {
  if (!(duration > 0.0)) throw std::invalid_argument("advance: the duration must be positive");
  const std::uint64_t n = dem::increment_steps(duration, dt_);  // before any wall moves
  if (dies) {
    if (dies_.empty()) throw std::invalid_argument("advance: this scene has no dies to move");
    if (!(dies->second > dies->first))
      throw std::invalid_argument("advance: the upper die must stay above the lower one");
    dies_.begin_motion(dies->first, dies->second, time_, duration);
  }
  if (profile) {
    if (profile_.empty())
      throw std::invalid_argument("advance: this scene has no revolved profile to move");
    profile_.begin_motion(*profile, time_, duration);
  }
  IncrementStats3D s = run_steps(n, duration / static_cast<double>(n), true);
  profile_.end_motion();
  dies_.end_motion();
  return s;
}

template <class Kernel>
IncrementStats3D Engine3D<Kernel>::run(std::uint64_t n) {
  return run_steps(n, dt_, false);
}

template <class Kernel>
IncrementStats3D Engine3D<Kernel>::run_steps(std::uint64_t n, double dt, bool moving) {
  const auto t0 = internal::Clock::now();
  IncrementStats3D s;
  s.steps = n;
  s.time_step = dt;
  StepTotals t;
  t.segment_force.assign(profile_.segments(), 0.0);
  double die_sum = 0.0, wall_sum = 0.0, profile_sum = 0.0;
  const double e0 = dissipated_;
  std::visit(
      [&](const auto& model) {
        for (std::uint64_t k = 0; k < n; ++k) {
          step(model, dt, t, true);
          die_sum += t.die_force;
          wall_sum += t.wall_force;
          profile_sum += t.profile_force;
          if ((k & 255) == 255) check_finite(moving ? "during an advance" : "during run()");
        }
      },
      model_);
  check_finite(moving ? "at the end of an advance" : "after run()");
  s.max_overlap = t.max_overlap;
  s.dissipated = dissipated_ - e0;
  s.mean_die_force = n ? die_sum / static_cast<double>(n) : 0.0;
  s.mean_wall_force = n ? wall_sum / static_cast<double>(n) : 0.0;
  s.mean_profile_force = n ? profile_sum / static_cast<double>(n) : 0.0;
  s.segment_force = std::move(t.segment_force);
  if (n)
    for (double& f : s.segment_force) f /= static_cast<double>(n);
  s.geometry = t.geometry;
  geometry_ += t.geometry;
  s.timings = t.timings;
  s.timings.total = internal::seconds_since(t0);
  return s;
}

}  // namespace mushy::dem3d
