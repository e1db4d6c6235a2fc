#pragma once
// Engine3D (template definitions, see engine3d_impl.h): the contact, liquid and body forces.
#include "dem_service/engine3d/engine3d_setup_impl.h"
#include "dem_service/liquid/cavity_flow.h"

namespace mushy::dem3d {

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

}  // namespace mushy::dem3d
