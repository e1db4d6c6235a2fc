#pragma once
// Engine3D (template definitions, see engine3d_impl.h): packing the cylinder (disposition,
// FIRE and quench relaxers).
#include "dem_service/engine3d/engine3d_setup_impl.h"

namespace mushy::dem3d {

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
  result.steps = relax_packing(grow, scale0, progress, residual);
  end_packing(radius, height, result.steps);
  result.geometry = geometry_;
  geometry_ = {};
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

// The packing's relaxation by packing.method; returns its steps.
template <class Kernel>
std::uint64_t Engine3D<Kernel>::relax_packing(bool grow, double scale0, const ProgressFn& progress,
                                              double& residual) {
  std::uint64_t steps = 0;
  const std::uint64_t budget = params_.packing_max_steps;
  if (grow) {
    const std::uint32_t stages = params_.packing_stages;
    for (std::uint32_t k = 0; k <= stages; ++k) {
      const double s = scale0 + (1.0 - scale0) * k / stages;
      const double tol =
          k == stages ? params_.packing_force_tolerance : 10.0 * params_.packing_force_tolerance;
      const std::uint64_t left = budget - std::min(budget, steps);
      const std::uint64_t share = k == stages ? left : left / (stages + 1 - k);
      steps += relax_fire(s, tol, share, residual);
      if (progress) progress("packing", static_cast<double>(k + 1) / (stages + 1));
    }
  } else {
    steps = relax_quench(budget, residual);
    if (progress) progress("packing", 1.0);
  }
  return steps;
}

// From the relaxed packing to the stroke's start: full-size grains at rest, fresh neighbour
// lists, the clock at zero; throws when a grain left the cylinder.
template <class Kernel>
void Engine3D<Kernel>::end_packing(double radius, double height, std::uint64_t steps) {
  Particles3D& p = particles_;
  p.a = full_a_;
  p.b = full_b_;
  for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz}) std::fill(f->begin(), f->end(), 0.0);
  rebuild_neighbours();
  neighbours_.clear_history();
  time_ = 0.0;
  steps_ = 0;
  dissipated_ = 0.0;
  // A relaxation that went unstable can throw grains through the walls without a NaN.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i], p.y[i]) > radius || p.z[i] < 0.0 || p.z[i] > height) {
      std::ostringstream msg;
      msg << "packing: grain " << i << " left the cylinder during the relaxation (after " << steps
          << " steps): lower time.safety or raise packing.max_steps";
      throw NumericalError(msg.str());
    }
}

}  // namespace mushy::dem3d
