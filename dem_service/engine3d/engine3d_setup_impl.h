#pragma once
// Engine3D (template definitions, see engine3d_impl.h): the step totals, construction, walls,
// masses, the time step and placing grains.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "dem_service/engine3d/engine3d.h"
#include "dem_service/engine3d/hcp_lattice.h"
#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/engine3d/time_step3d.h"
#include "dem_service/metrics/metrics3d.h"
#include "support/random.h"

namespace mushy::dem3d {

namespace internal {
using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
// A kernel with options is built from the params; one without is default-constructed.
template <class Kernel>
Kernel make_kernel(const Engine3DParams& p) {
  if constexpr (std::is_constructible_v<Kernel, const Engine3DParams&>)
    return Kernel(p);
  else
    return Kernel{};
}
}  // namespace internal

// Listed entries per thread below which the loops stay on one thread (a wake-up costs a few
// microseconds: about 16 spheroid pairs). Sphere pairs, cheap like discs, stay on one thread
// (the 2D discs measured slower on two).
template <class Kernel>
constexpr std::size_t kPairsPerThread3D = requires {
  Kernel::kIsotropic;
}
? std::numeric_limits<std::size_t>::max() / 4 : 16;
constexpr std::size_t kBodyPerThread3D = 64;         // drag with the meridian mean-value sum
constexpr std::size_t kIntegratePerThread3D = 2048;  // tens of ns per grain

template <class Kernel>
struct Engine3D<Kernel>::StepTotals {
  std::uint64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
  double die_force = 0.0;      // upper die, this step
  double wall_force = 0.0;     // all walls, this step
  double profile_force = 0.0;  // the revolved profile, this step
  // Σ over the steps so far of each profile segment's normal force (run_steps sizes it to the
  // profile's segments; left empty, e.g. while packing, nothing is recorded).
  std::vector<double> segment_force;
  double dissipation = 0.0;  // W, this step
  GeometryCounters3D geometry;
  Timings timings;
};

template <class Kernel>
Engine3D<Kernel>::Engine3D(const Engine3DParams& params)
    : params_(params),
      kernel_(internal::make_kernel<Kernel>(params)),
      model_(make_contact_model<3>(params.normal_law, params.tangential_law, params.laws)),
      packing_model_(make_packing_model<3>(params.normal_law, params.laws)),
      // run.threads = 0 gives one thread here: the chapter-4 case (293 spheroids) measured 1.3x
      // slower on two (bench/dem_threads.py), its serial integration slowed by the spinning
      // worker; a set run.threads is taken as it is.
      pool_(std::make_unique<dem::ThreadPool>(params.threads > 0 ? params.threads : 1)),
      thread_geometry_(pool_->size()) {
  validate(params_);
  drag_.viscosity = params_.liquid_viscosity;
  drag_.coefficient = params_.drag_coefficient;
  drag_.moment_coefficient = params_.drag_moment_coefficient;
}

// ---------------------------------------------------------------- walls

template <class Kernel>
void Engine3D<Kernel>::set_dies(double lower, double upper) {
  if (!(upper > lower))
    throw std::invalid_argument("dies: the upper die (z = " + std::to_string(upper) +
                                ") must be above the lower one (z = " + std::to_string(lower) +
                                ")");
  dies_ = DiePlanes3D(lower, upper);
  neighbours_.invalidate();
}

template <class Kernel>
void Engine3D<Kernel>::set_profile(std::vector<Vec2> nodes) {
  profile_ = RevolvedProfile(std::move(nodes));
  neighbours_.invalidate();
}

template <class Kernel>
void Engine3D<Kernel>::clear_walls() {
  dies_ = DiePlanes3D{};
  profile_ = RevolvedProfile{};
  neighbours_.invalidate();
}

// ---------------------------------------------------------------- setup

template <class Kernel>
void Engine3D<Kernel>::set_masses() {
  Particles3D& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.mass[i] = params_.density * Kernel::volume(full_a_[i], full_b_[i]) * params_.mass_scaling;
    const Vec3 inertia = Kernel::inertia(p.mass[i], full_a_[i], full_b_[i]);
    p.i_perp[i] = inertia.x;
    p.i_axis[i] = inertia.z;
  }
}

template <class Kernel>
void Engine3D<Kernel>::choose_time_step() {
  const double k = std::visit(
      [](const auto& m) { return std::max(m.normal_stiffness(), m.tangential_stiffness()); },
      model_);
  const double zeta =
      std::max(params_.laws.normal_damping_ratio, params_.laws.tangential_damping_ratio);
  dt_critical_ = critical_time_step_3d(particles_, k, zeta).dt;
  dt_ = dem::chosen_time_step(params_.time_step, params_.safety, dt_critical_, k,
                              *std::min_element(particles_.mass.begin(), particles_.mass.end()));
}

template <class Kernel>
void Engine3D<Kernel>::place(const Particles3D& grains) {
  const std::size_t n = grains.size();
  if (n == 0) throw std::invalid_argument("place: no grains given");
  particles_ = grains;
  Particles3D& p = particles_;
  for (auto* f : p.fields())
    if (f->size() != n) f->assign(n, 0.0);
  if (grains.qw.size() != n) p.qw.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p.a[i] > 0.0 && p.b[i] > 0.0))
      throw std::invalid_argument("place: grain " + std::to_string(i) +
                                  " needs positive semi-axes a and b");
    p.set_orientation(i, normalized(p.orientation(i)));
  }
  full_a_ = p.a;
  full_b_ = p.b;
  r_min_ = *std::min_element(full_b_.begin(), full_b_.end());
  set_masses();
  choose_time_step();
  neighbours_ = NeighbourList3D{};
  rebuild_neighbours();
  time_ = 0.0;
  steps_ = 0;
  dissipated_ = 0.0;
  geometry_ = {};
}

}  // namespace mushy::dem3d
