#pragma once
// The template definitions of Engine3D. Included by engine3d.cc, which instantiates the
// sphere engine; a new shape kernel instantiates Engine3D<ItsKernel> by including this file.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "dem_service/engine3d/engine3d.h"
#include "dem_service/engine3d/hcp_lattice.h"
#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/engine3d/time_step3d.h"
#include "dem_service/liquid/cavity_flow.h"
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
      packing_model_(make_packing_model<3>(params.normal_law, params.laws)) {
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

// ---------------------------------------------------------------- forces

template <class Kernel>
void Engine3D<Kernel>::overlap_error(std::size_t i, std::size_t j, double ratio,
                                     const char* what) const {
  std::ostringstream m;
  m << "grain " << i;
  if (what == nullptr)
    m << " and grain " << j;
  else
    m << " and the " << what << " (feature " << j << ")";
  m << " overlap by " << ratio << " of the minor semi-axis at step " << steps_ << ", t = " << time_
    << " s (limit time.max_overlap = " << params_.max_overlap
    << "): the time step is too large for the stiffness, or the walls move too fast for the "
       "mass scaling";
  throw NumericalError(m.str());
}

template <class Kernel>
Vec3 Engine3D<Kernel>::wall_velocity(const WallEntry3D& w, const Contact3D& c) const {
  switch (w.kind) {
    case WallKind3D::kPlane:
      return dies_.velocity(w.feature);
    case WallKind3D::kSegment: {
      const Meridian m = meridian(particles_.position(w.grain));
      const Vec2 a = profile_.node(w.feature), d = profile_.node(w.feature + 1) - a;
      const double t = std::clamp(dot(meridian(c.point).rz - a, d) / norm2(d), 0.0, 1.0);
      return lift(m, profile_.segment_velocity(w.feature, t));
    }
    case WallKind3D::kRing:
      return lift(meridian(particles_.position(w.grain)), profile_.node_velocity(w.feature));
  }
  return {};
}

template <class Kernel>
Contact3D Engine3D<Kernel>::wall_geometry(const WallEntry3D& w) const {
  switch (w.kind) {
    case WallKind3D::kPlane:
      return kernel_.plane(particles_, w.grain, dies_.point(w.feature),
                           dies_.inward_normal(w.feature));
    case WallKind3D::kSegment:
      return kernel_.segment(particles_, w.grain, profile_, w.feature);
    case WallKind3D::kRing:
      return kernel_.ring(particles_, w.grain, profile_, w.feature);
  }
  return {};
}

template <class Kernel>
Contact3D Engine3D<Kernel>::pair_geometry(const PairEntry3D& e) const {
  GeometryCounters3D unused;
  double warm = e.warm;
  return kernel_.pair(particles_, e.i, e.j, &warm, unused);
}

template <class Kernel>
template <class Model>
void Engine3D<Kernel>::forces(const Model& model, double dt, StepTotals& t, bool check_overlap) {
  Particles3D& p = particles_;
  const auto t0 = internal::Clock::now();
  for (PairEntry3D& e : neighbours_.pairs()) {
    const std::size_t i = e.i, j = e.j;
    const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
    const double reach = p.bounding_radius(i) + p.bounding_radius(j);
    if (dx * dx + dy * dy + dz * dz >= reach * reach) {
      e.touching = false;
      e.gamma = {};
      e.warm = std::nan("");
      continue;
    }
    const Contact3D c = kernel_.pair(p, i, j, &e.warm, t.geometry);
    if (!c.touching) {
      e.touching = false;
      e.gamma = {};
      continue;
    }
    e.touching = true;
    const Vec3 ri = c.point - p.position(i), rj = c.point - p.position(j);
    const Vec3 vi = p.velocity(i) + cross(p.omega(i), ri);
    const Vec3 vj = p.velocity(j) + cross(p.omega(j), rj);
    const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
    const ContactLoad3D load = model.evaluate(c, {vj - vi, m_eff, params_.friction, dt}, e.gamma);
    p.add_force(j, load.force);
    p.add_force(i, -load.force);
    p.add_torque(j, cross(rj, load.force));  // [4.21–4.23]
    p.add_torque(i, -cross(ri, load.force));
    ++t.contacts;
    t.dissipation += load.dissipation;
    const double ratio = c.overlap / std::min(p.b[i], p.b[j]);
    t.max_overlap = std::max(t.max_overlap, ratio);
    if (check_overlap && ratio > params_.max_overlap) overlap_error(i, j, ratio, nullptr);
  }
  for (WallEntry3D& w : neighbours_.walls()) {
    const std::size_t g = w.grain;
    const Contact3D c = wall_geometry(w);
    if (!c.converged) ++t.geometry.wall_failures;
    if (!c.touching) {
      w.touching = false;
      w.gamma = {};
      continue;
    }
    w.touching = true;
    const Vec3 r = c.point - p.position(g);
    const Vec3 vg = p.velocity(g) + cross(p.omega(g), r);
    const ContactLoad3D load = model.evaluate(
        c, {vg - wall_velocity(w, c), p.mass[g], params_.wall_friction, dt}, w.gamma);
    p.add_force(g, load.force);
    p.add_torque(g, cross(r, load.force));
    ++t.wall_contacts;
    t.wall_force += load.normal_force;
    if (w.kind == WallKind3D::kPlane) {
      if (w.feature == 1) t.die_force += load.normal_force;
    } else {
      t.profile_force += load.normal_force;
      if (!t.segment_force.empty()) {
        if (w.kind == WallKind3D::kSegment) {
          t.segment_force[w.feature] += load.normal_force;
        } else {
          // A ring edge (reflex node k) joins segments k − 1 and k; the contact at the edge
          // belongs to both frustums equally, so half its force goes to each. Reflex nodes
          // are interior, so both segments exist.
          t.segment_force[w.feature - 1] += 0.5 * load.normal_force;
          t.segment_force[w.feature] += 0.5 * load.normal_force;
        }
      }
    }
    t.dissipation += load.dissipation;
    const double ratio = c.overlap / p.b[g];
    t.max_overlap = std::max(t.max_overlap, ratio);
    if (check_overlap && ratio > params_.max_overlap)
      overlap_error(g, w.feature, ratio, w.kind == WallKind3D::kPlane ? "die" : "revolved profile");
  }
  t.timings.contact += internal::seconds_since(t0);
}

template <class Kernel>
void Engine3D<Kernel>::liquid_and_body_forces(StepTotals& t) {
  const auto t0 = internal::Clock::now();
  Particles3D& p = particles_;
  const bool gravity = norm2(params_.gravity) > 0.0;
  const bool drag = params_.liquid == LiquidKind3D::kDrag;
  const bool flow = params_.liquid_follows_cavity && profile_.moving();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (gravity) p.add_force(i, params_.gravity * p.mass[i]);
    if (!drag) continue;
    // [4.24, 4.25] on the grain's velocity relative to the liquid, which moves with the cavity.
    Vec3 v = p.velocity(i);
    if (flow) {
      const Meridian m = meridian(p.position(i));
      v = v - lift(m, dem::liquid::meridian_mean_value_velocity(profile_.node_list(),
                                                                profile_.velocities(), m.rz));
    }
    const double speed = norm(v);
    if (speed > 0.0) {
      const Vec3 f = drag_.force(v, p.b[i], Kernel::width_across(p, i, v / speed));
      p.add_force(i, f);
      t.dissipation -= dot(f, p.velocity(i));  // the work drag takes from the grains
    }
    if (drag_.moment_coefficient > 0.0) {
      const Vec3 m = drag_.moment(p.omega(i), p.b[i]);
      p.add_torque(i, m);
      t.dissipation -= dot(m, p.omega(i));
    }
  }
  t.timings.liquid += internal::seconds_since(t0);
}

template <class Kernel>
void Engine3D<Kernel>::integrate(double dt, StepTotals& t) {
  const auto t0 = internal::Clock::now();
  Particles3D& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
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
  if (params_.time_step) {
    if (*params_.time_step > dt_critical_) {
      std::ostringstream m;
      m << "time.time_step = " << *params_.time_step << " s exceeds the critical time step "
        << dt_critical_ << " s of this case (spring " << k << " N/m, lightest grain "
        << *std::min_element(particles_.mass.begin(), particles_.mass.end())
        << " kg after mass scaling): use a step below it, raise time.mass_scaling, or unset "
           "time.time_step to take time.safety x critical";
      throw std::invalid_argument(m.str());
    }
    dt_ = *params_.time_step;
  } else {
    dt_ = params_.safety * dt_critical_;
  }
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

// ---------------------------------------------------------------- packing

template <class Kernel>
double Engine3D<Kernel>::residual_force() const {
  const double k = packing_model_.normal.stiffness;
  const Particles3D& p = particles_;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max(worst, norm(p.force(i) - params_.gravity * p.mass[i]) / (k * p.b[i]));
  return worst;
}

// The thesis's relaxation (spec section 5): plain dynamics with the cavity fixed, all velocities
// zeroed every quench_interval steps, until the largest net force is below the tolerance.
template <class Kernel>
std::uint64_t Engine3D<Kernel>::relax_quench(std::uint64_t max_steps, double& residual) {
  Particles3D& p = particles_;
  StepTotals t;
  std::uint64_t n = 0;
  while (n < max_steps) {
    step(packing_model_, dt_, t, false);
    ++n;
    if (n % params_.quench_interval == 0) {
      check_finite("during packing");
      residual = residual_force();
      if (residual < params_.packing_force_tolerance) break;
      for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        std::fill(f->begin(), f->end(), 0.0);
    }
  }
  geometry_ += t.geometry;
  return n;
}

// FIRE (Bitzek et al., PRL 97, 170201, 2006), as in the 2D engine: damped dynamics steering the
// velocity toward the force, restarting on any uphill step.
template <class Kernel>
std::uint64_t Engine3D<Kernel>::relax_fire(double scale, double tolerance, std::uint64_t max_steps,
                                           double& residual) {
  Particles3D& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.a[i] = full_a_[i] * scale;
    p.b[i] = full_b_[i] * scale;
  }
  for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(f->begin(), f->end(), 0.0);
  neighbours_.invalidate();
  constexpr int kDelay = 5;
  constexpr double kGrow = 1.1, kShrink = 0.5, kAlpha0 = 0.1, kAlphaShrink = 0.99;
  // Several contacts per grain stiffen the system beyond the one-spring bound of the critical
  // step (12 neighbours in a dense packing): FIRE's growing step is capped at half of it.
  const double dt_max = 0.5 * dt_critical_;
  double dt = 0.5 * dt_, alpha = kAlpha0;
  int since_uphill = 0;
  StepTotals t;
  std::uint64_t n = 0;
  while (n < max_steps) {
    step(packing_model_, dt, t, false);
    ++n;
    if (n % 64 == 0) check_finite("during packing");
    residual = residual_force();
    if (residual < tolerance) break;
    double power = 0.0, v2 = 0.0, f2 = 0.0, w2 = 0.0, m2 = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      power += dot(p.force(i), p.velocity(i)) + dot(p.torque(i), p.omega(i));
      v2 += norm2(p.velocity(i));
      f2 += norm2(p.force(i));
      w2 += norm2(p.omega(i));
      m2 += norm2(p.torque(i));
    }
    if (power > 0.0) {
      const double sv = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
      const double sw = m2 > 0.0 ? alpha * std::sqrt(w2 / m2) : 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.set_velocity(i, p.velocity(i) * (1.0 - alpha) + p.force(i) * sv);
        p.set_omega(i, p.omega(i) * (1.0 - alpha) + p.torque(i) * sw);
      }
      if (++since_uphill > kDelay) {
        dt = std::min(dt * kGrow, dt_max);
        alpha *= kAlphaShrink;
      }
    } else {
      since_uphill = 0;
      dt *= kShrink;
      alpha = kAlpha0;
      for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
        std::fill(f->begin(), f->end(), 0.0);
    }
  }
  geometry_ += t.geometry;
  return n;
}

template <class Kernel>
PackingResult3D Engine3D<Kernel>::pack_cylinder(double radius, double height,
                                                const ProgressFn& progress) {
  const auto t0 = internal::Clock::now();
  const std::uint32_t n = params_.count;
  if (n == 0) throw std::invalid_argument("grains.count must be at least 1 to pack");
  if (!(radius > 0.0 && height > 0.0))
    throw std::invalid_argument("pack_cylinder: radius and height must be positive");
  const double alpha = params_.aspect_ratio;
  // ψ π R² H = n (4/3) π α r³
  const double volume = std::numbers::pi * radius * radius * height;
  const double r = std::cbrt(params_.solid_fraction * volume / (n * spheroid_volume(alpha, 1.0)));
  const double a = alpha * r;
  set_dies(0.0, height);
  set_profile({{radius, 0.0}, {radius, height}});

  Random rng(params_.seed);
  Particles3D grains;
  grains.resize(n);
  PackingResult3D result;
  const bool grow = params_.packing == PackingMethod3D::kGrowRelax;
  const double scale0 = grow ? params_.packing_initial_scale : 1.0;
  if (grow) {
    // Uniform in the cylinder, a (scaled) bounding radius inside the walls.
    const double m = a * scale0, rr = radius - m;
    if (!(rr > 0.0 && height > 2.0 * m))
      throw std::invalid_argument("pack_cylinder: the cylinder is too small for the grains");
    for (std::uint32_t i = 0; i < n;) {
      const Vec3 c{rng.uniform(-rr, rr), rng.uniform(-rr, rr), rng.uniform(m, height - m)};
      if (c.x * c.x + c.y * c.y > rr * rr) continue;
      grains.set_position(i++, c);
    }
  } else {
    const HcpFill fill = hcp_fill_cylinder(n, radius, height, params_.packing_wall_margin * a, rng);
    for (std::uint32_t i = 0; i < n; ++i) grains.set_position(i, fill.centres[i]);
    result.lattice_spacing = fill.spacing;
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    grains.set_orientation(i, random_orientation(rng));
    grains.a[i] = a;
    grains.b[i] = r;
  }
  place(grains);
  result.initial_max_overlap = measure().max_overlap;

  double residual = 0.0;
  const std::uint64_t budget = params_.packing_max_steps;
  if (grow) {
    const std::uint32_t stages = params_.packing_stages;
    for (std::uint32_t k = 0; k <= stages; ++k) {
      const double s = scale0 + (1.0 - scale0) * k / stages;
      const double tol =
          k == stages ? params_.packing_force_tolerance : 10.0 * params_.packing_force_tolerance;
      const std::uint64_t left = budget - std::min(budget, result.steps);
      const std::uint64_t share = k == stages ? left : left / (stages + 1 - k);
      result.steps += relax_fire(s, tol, share, residual);
      if (progress) progress("packing", static_cast<double>(k + 1) / (stages + 1));
    }
  } else {
    result.steps = relax_quench(budget, residual);
    if (progress) progress("packing", 1.0);
  }
  Particles3D& p = particles_;
  p.a = full_a_;
  p.b = full_b_;
  for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(f->begin(), f->end(), 0.0);
  rebuild_neighbours();
  neighbours_.clear_history();
  time_ = 0.0;
  steps_ = 0;
  dissipated_ = 0.0;
  result.geometry = geometry_;
  geometry_ = {};
  // A relaxation that went unstable can throw grains through the walls without a NaN.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i], p.y[i]) > radius || p.z[i] < 0.0 || p.z[i] > height) {
      std::ostringstream msg;
      msg << "packing: grain " << i << " left the cylinder during the relaxation (after "
          << result.steps << " steps): lower time.safety or raise packing.max_steps";
      throw NumericalError(msg.str());
    }
  const Measures3D m = measure();
  result.residual_force = residual;
  result.converged = residual < params_.packing_force_tolerance;
  result.max_overlap = m.max_overlap;
  result.mean_overlap = m.mean_overlap;
  result.solid_fraction = m.solid_fraction;
  result.alignment = m.alignment;
  result.minor_semi_axis = r;
  result.time_step = dt_;
  result.critical_time_step = dt_critical_;
  result.wall_time = internal::seconds_since(t0);
  return result;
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
  const auto steps = static_cast<std::uint64_t>(std::ceil(duration / dt_ * (1.0 - 1e-12)));
  const std::uint64_t n = std::max<std::uint64_t>(steps, 1);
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
  s.contact_evaluations = t.geometry.evaluations;
  s.contact_failures = t.geometry.failures;
  s.geometry = t.geometry;
  geometry_ += t.geometry;
  s.timings = t.timings;
  s.timings.total = internal::seconds_since(t0);
  return s;
}

// ---------------------------------------------------------------- state, measures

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
inline std::string exact(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
}  // namespace internal

template <class Kernel>
void Engine3D<Kernel>::write_state(dem::StateWriter& w) const {
  if (particles_.size() == 0)
    throw std::invalid_argument(
        "write_state: the engine has no grains yet (place() or pack_cylinder() first)");
  w.begin_section("engine3d");
  w.put_parameters(state_parameters_3d(params_, Kernel::name));
  for (const auto* f : const_cast<Particles3D&>(particles_).fields()) w.put_doubles(*f);
  w.put_doubles(full_a_);
  w.put_doubles(full_b_);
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
      *f = r.get_doubles(internal::kParticleFields3D[k++], n);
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
  std::vector<double> full_a = r.get_doubles("full_a", n), full_b = r.get_doubles("full_b", n);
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
  if (!(dt > 0.0) || !(dt_critical >= dt) || !(r_min > 0.0) || !std::isfinite(time) ||
      !std::isfinite(dissipated))
    r.fail("time_step = " + internal::exact(dt) + ", critical_time_step = " +
           internal::exact(dt_critical) + ", minor_semi_axis = " + internal::exact(r_min) +
           ", time = " + internal::exact(time) + ", dissipated = " + internal::exact(dissipated) +
           ": needs 0 < time_step <= critical_time_step, a positive semi-axis, a finite time "
           "and energy");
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

template <class Kernel>
std::vector<double> Engine3D<Kernel>::segment_pressure(const IncrementStats3D& stats) const {
  if (profile_.empty() || stats.segment_force.size() != profile_.segments()) return {};
  std::vector<double> p(stats.segment_force.size(), 0.0);
  for (std::size_t s = 0; s < p.size(); ++s) {
    const double area = profile_.segment_area(s);
    p[s] = area > 0.0 ? stats.segment_force[s] / area : 0.0;
  }
  return p;
}

template <class Kernel>
double Engine3D<Kernel>::elastic_energy() const {
  return std::visit(
      [&](const auto& model) {
        double e = 0.0;
        for (const PairEntry3D& pe : neighbours_.pairs())
          if (pe.touching) e += model.energy(pair_geometry(pe).overlap, pe.gamma);
        for (const WallEntry3D& w : neighbours_.walls())
          if (w.touching) e += model.energy(wall_geometry(w).overlap, w.gamma);
        return e;
      },
      model_);
}

template <class Kernel>
double Engine3D<Kernel>::total_energy() const {
  const Measures3D m = measure();
  return m.kinetic_energy + m.elastic_energy + m.potential_energy;
}

template <class Kernel>
std::size_t Engine3D<Kernel>::memory_bytes() const {
  std::size_t bytes = neighbours_.memory_bytes();
  for (auto* f : const_cast<Particles3D&>(particles_).fields())
    bytes += f->capacity() * sizeof(double);
  return bytes + (full_a_.capacity() + full_b_.capacity()) * sizeof(double);
}

template <class Kernel>
Measures3D Engine3D<Kernel>::measure() const {
  Measures3D m;
  const Particles3D& p = particles_;
  m.alignment = alignment_3d(p);
  m.kinetic_energy = kinetic_energy_3d(p);
  m.elastic_energy = elastic_energy();
  for (std::size_t i = 0; i < p.size(); ++i)
    m.potential_energy -= p.mass[i] * dot(params_.gravity, p.position(i));
  m.dissipated = dissipated_;
  m.geometry = geometry_;
  double grains = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) grains += Kernel::volume(p.a[i], p.b[i]);
  if (!profile_.empty())
    m.cavity_volume =
        dies_.empty() ? profile_.volume() : profile_.volume(dies_.lower(), dies_.upper());
  else
    m.cavity_volume = std::nan("");
  m.solid_fraction = grains / m.cavity_volume;
  // Contacts and overlaps at this instant, from the geometry.
  double sum = 0.0;
  for (const PairEntry3D& e : neighbours_.pairs()) {
    const Contact3D c = pair_geometry(e);
    if (!c.touching) continue;
    const double ratio = c.overlap / std::min(p.b[e.i], p.b[e.j]);
    sum += ratio;
    m.max_overlap = std::max(m.max_overlap, ratio);
    ++m.contacts;
  }
  m.mean_overlap = m.contacts ? sum / m.contacts : 0.0;
  const double k = std::visit([](const auto& model) { return model.normal_stiffness(); }, model_);
  for (const WallEntry3D& w : neighbours_.walls()) {
    const Contact3D c = wall_geometry(w);
    if (!c.touching) continue;
    ++m.wall_contacts;
    m.max_overlap = std::max(m.max_overlap, c.overlap / p.b[w.grain]);
    if (w.kind == WallKind3D::kPlane) m.die_force[w.feature] += k * c.overlap;
  }
  return m;
}

}  // namespace mushy::dem3d
