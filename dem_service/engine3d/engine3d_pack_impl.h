#pragma once
// Engine3D (template definitions, see engine3d_impl.h): packing the cylinder (disposition,
// FIRE and quench relaxers).
#include "dem_service/common/fire.h"
#include "dem_service/common/growth_schedule.h"
#include "dem_service/common/quench.h"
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

// The thesis's relaxation (common/quench.h).
template <class Kernel>
std::uint64_t Engine3D<Kernel>::relax_quench(std::uint64_t max_steps, double& residual) {
  Particles3D& p = particles_;
  StepTotals t;
  const std::uint64_t n = dem::relax_quenching(
      params_.quench_interval, params_.packing_force_tolerance, max_steps,
      [&] { step(packing_model_, dt_, t, false); },
      [&] {
        check_finite("during packing");
        return residual_force();
      },
      [&] {
        for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
          std::fill(f->begin(), f->end(), 0.0);
      },
      residual);
  geometry_ += t.geometry;
  return n;
}

// FIRE (common/fire.h) over the grains' three velocities and three spins.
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
  // Several contacts per grain stiffen the system beyond the one-spring bound of the critical
  // step (12 neighbours in a dense packing): FIRE's growing step is capped at half of it.
  dem::Fire fire(0.5 * dt_, 0.5 * dt_critical_);
  StepTotals t;
  std::uint64_t n = 0;
  while (n < max_steps) {
    step(packing_model_, fire.dt(), t, false);
    ++n;
    if (n % 64 == 0) check_finite("during packing");
    residual = residual_force();
    if (residual < tolerance) break;
    dem::FirePowers s;
    for (std::size_t i = 0; i < p.size(); ++i) {
      s.power += dot(p.force(i), p.velocity(i)) + dot(p.torque(i), p.omega(i));
      s.v2 += norm2(p.velocity(i));
      s.f2 += norm2(p.force(i));
      s.w2 += norm2(p.omega(i));
      s.m2 += norm2(p.torque(i));
    }
    fire.update(
        s,
        [&](double keep, double sv, double sw) {
          for (std::size_t i = 0; i < p.size(); ++i) {
            p.set_velocity(i, p.velocity(i) * keep + p.force(i) * sv);
            p.set_omega(i, p.omega(i) * keep + p.torque(i) * sw);
          }
        },
        [&] {
          for (auto* f : {&p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz})
            std::fill(f->begin(), f->end(), 0.0);
        });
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
  result.set_packed(m, residual, params_.packing_force_tolerance);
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
    steps = dem::relax_growing(
        scale0, params_.packing_stages, params_.packing_force_tolerance, budget, progress,
        [&](double s, double tol, std::uint64_t share, double& res) {
          return relax_fire(s, tol, share, res);
        },
        residual);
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
