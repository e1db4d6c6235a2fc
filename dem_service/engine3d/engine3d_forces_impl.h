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

// One listed pair: its contact history (e) is its own, so pairs run on any thread.
template <class Kernel>
template <class Model>
[[gnu::always_inline]] inline PairLoad3D Engine3D<Kernel>::pair_load(
    const Model& model, double dt, PairEntry3D& e, GeometryCounters3D& geometry) const {
  const Particles3D& p = particles_;
  const std::size_t i = e.i, j = e.j;
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
  const double reach = p.bounding_radius(i) + p.bounding_radius(j);
  if (dx * dx + dy * dy + dz * dz >= reach * reach) {
    e.touching = false;
    e.gamma = {};
    e.warm = std::nan("");
    return {};
  }
  const Contact3D c = kernel_.pair(p, i, j, &e.warm, geometry);
  if (!c.touching) {
    e.touching = false;
    e.gamma = {};
    return {};
  }
  e.touching = true;
  const Vec3 ri = c.point - p.position(i), rj = c.point - p.position(j);
  const Vec3 vi = p.velocity(i) + cross(p.omega(i), ri);
  const Vec3 vj = p.velocity(j) + cross(p.omega(j), rj);
  const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  const ContactLoad3D load = model.evaluate(c, {vj - vi, m_eff, params_.friction, dt}, e.gamma);
  return {load.force,
          cross(ri, load.force),
          cross(rj, load.force),
          load.dissipation,
          c.overlap / std::min(p.b[i], p.b[j]),
          true};
}

template <class Kernel>
[[gnu::always_inline]] inline void Engine3D<Kernel>::add_pair_load(const PairEntry3D& e,
                                                                   const PairLoad3D& l,
                                                                   StepTotals& t,
                                                                   bool check_overlap) {
  if (!l.touching) return;
  Particles3D& p = particles_;
  const std::size_t i = e.i, j = e.j;
  p.add_force(j, l.force);
  p.add_force(i, -l.force);
  p.add_torque(j, l.torque_j);  // [4.21–4.23]
  p.add_torque(i, -l.torque_i);
  ++t.contacts;
  t.dissipation += l.dissipation;
  t.max_overlap = std::max(t.max_overlap, l.overlap_ratio);
  if (check_overlap && l.overlap_ratio > params_.max_overlap)
    overlap_error(i, j, l.overlap_ratio, nullptr);
}

template <class Kernel>
template <class Model>
[[gnu::always_inline]] inline WallLoad3D Engine3D<Kernel>::wall_load(const Model& model, double dt,
                                                                     WallEntry3D& w) const {
  const Particles3D& p = particles_;
  const std::size_t g = w.grain;
  const Contact3D c = wall_geometry(w);
  if (!c.touching) {
    w.touching = false;
    w.gamma = {};
    WallLoad3D l;
    l.converged = c.converged;
    return l;
  }
  w.touching = true;
  const Vec3 r = c.point - p.position(g);
  const Vec3 vg = p.velocity(g) + cross(p.omega(g), r);
  const ContactLoad3D load =
      model.evaluate(c, {vg - wall_velocity(w, c), p.mass[g], params_.wall_friction, dt}, w.gamma);
  return {load.force, cross(r, load.force), load.normal_force, load.dissipation, c.overlap / p.b[g],
          true,       c.converged};
}

template <class Kernel>
[[gnu::always_inline]] inline void Engine3D<Kernel>::add_wall_load(const WallEntry3D& w,
                                                                   const WallLoad3D& l,
                                                                   StepTotals& t,
                                                                   bool check_overlap) {
  if (!l.converged) ++t.geometry.wall_failures;
  if (!l.touching) return;
  Particles3D& p = particles_;
  const std::size_t g = w.grain;
  p.add_force(g, l.force);
  p.add_torque(g, l.torque);
  ++t.wall_contacts;
  t.wall_force += l.normal_force;
  if (w.kind == WallKind3D::kPlane) {
    if (w.feature == 1) t.die_force += l.normal_force;
  } else {
    t.profile_force += l.normal_force;
    if (!t.segment_force.empty()) {
      if (w.kind == WallKind3D::kSegment) {
        t.segment_force[w.feature] += l.normal_force;
      } else {
        // A ring edge (reflex node k) joins segments k − 1 and k; the contact at the edge
        // belongs to both frustums equally, so half its force goes to each. Reflex nodes
        // are interior, so both segments exist.
        t.segment_force[w.feature - 1] += 0.5 * l.normal_force;
        t.segment_force[w.feature] += 0.5 * l.normal_force;
      }
    }
  }
  t.dissipation += l.dissipation;
  t.max_overlap = std::max(t.max_overlap, l.overlap_ratio);
  if (check_overlap && l.overlap_ratio > params_.max_overlap)
    overlap_error(g, w.feature, l.overlap_ratio,
                  w.kind == WallKind3D::kPlane ? "die" : "revolved profile");
}

// The geometry and law of every listed pair and wall feature, added into the grains in list
// order. On several threads each computes its share of both lists into pair_loads_ and
// wall_loads_ first; on one the loads are added as they come (the same additions in the same
// order).
template <class Kernel>
template <class Model>
void Engine3D<Kernel>::forces(const Model& model, double dt, StepTotals& t, bool check_overlap) {
  const auto t0 = internal::Clock::now();
  auto& pairs = neighbours_.pairs();
  auto& walls = neighbours_.walls();
  const unsigned use = pool_->chunks(pairs.size() + walls.size(), kPairsPerThread3D<Kernel>);
  if (use == 1) {
    for (PairEntry3D& e : pairs)
      add_pair_load(e, pair_load(model, dt, e, t.geometry), t, check_overlap);
    for (WallEntry3D& w : walls) add_wall_load(w, wall_load(model, dt, w), t, check_overlap);
    t.timings.contact += internal::seconds_since(t0);
    return;
  }
  pair_loads_.resize(pairs.size());
  wall_loads_.resize(walls.size());
  for (auto& g : thread_geometry_) g = {};
  pool_->for_each_chunk(use, [&](unsigned k) {
    using dem::ThreadPool;
    const std::size_t pe = ThreadPool::chunk_begin(pairs.size(), use, k + 1);
    for (std::size_t n = ThreadPool::chunk_begin(pairs.size(), use, k); n < pe; ++n)
      pair_loads_[n] = pair_load(model, dt, pairs[n], thread_geometry_[k]);
    const std::size_t we = ThreadPool::chunk_begin(walls.size(), use, k + 1);
    for (std::size_t n = ThreadPool::chunk_begin(walls.size(), use, k); n < we; ++n)
      wall_loads_[n] = wall_load(model, dt, walls[n]);
  });
  for (const auto& g : thread_geometry_) t.geometry += g;
  for (std::size_t n = 0; n < pairs.size(); ++n)
    add_pair_load(pairs[n], pair_loads_[n], t, check_overlap);
  for (std::size_t n = 0; n < walls.size(); ++n)
    add_wall_load(walls[n], wall_loads_[n], t, check_overlap);
  t.timings.contact += internal::seconds_since(t0);
}

template <class Kernel>
void Engine3D<Kernel>::liquid_and_body_forces(StepTotals& t) {
  const auto t0 = internal::Clock::now();
  Particles3D& p = particles_;
  const bool gravity = norm2(params_.gravity) > 0.0;
  const bool drag = params_.liquid == LiquidKind3D::kDrag;
  const bool flow = params_.liquid_follows_cavity && profile_.moving();
  // [4.24, 4.25] on the grain's velocity relative to the liquid, which moves with the cavity.
  const auto load = [&](std::size_t i) -> BodyLoad3D {
    BodyLoad3D l;
    Vec3 v = p.velocity(i);
    if (flow) {
      const Meridian m = meridian(p.position(i));
      v = v - lift(m, dem::liquid::meridian_mean_value_velocity(profile_.node_list(),
                                                                profile_.velocities(), m.rz));
    }
    const double speed = norm(v);
    if (speed > 0.0) {
      l.drag = drag_.force(v, p.b[i], Kernel::width_across(p, i, v / speed));
      l.drag_power = dot(l.drag, p.velocity(i));
      l.has_drag = true;
    }
    if (drag_.moment_coefficient > 0.0) {
      l.moment = drag_.moment(p.omega(i), p.b[i]);
      l.moment_power = dot(l.moment, p.omega(i));
      l.has_moment = true;
    }
    return l;
  };
  const auto add = [&](std::size_t i, const BodyLoad3D& l) {
    if (gravity) p.add_force(i, params_.gravity * p.mass[i]);
    if (l.has_drag) {
      p.add_force(i, l.drag);
      t.dissipation -= l.drag_power;  // the work drag takes from the grains
    }
    if (l.has_moment) {
      p.add_torque(i, l.moment);
      t.dissipation -= l.moment_power;
    }
  };
  const unsigned use =
      drag ? pool_->chunks(p.size(), flow ? kBodyPerThread3D : kIntegratePerThread3D) : 1;
  if (use == 1) {
    for (std::size_t i = 0; i < p.size(); ++i) add(i, drag ? load(i) : BodyLoad3D{});
  } else {
    body_loads_.resize(p.size());
    pool_->for_each_chunk(use, [&](unsigned k) {
      const std::size_t e = dem::ThreadPool::chunk_begin(p.size(), use, k + 1);
      for (std::size_t i = dem::ThreadPool::chunk_begin(p.size(), use, k); i < e; ++i)
        body_loads_[i] = load(i);
    });
    for (std::size_t i = 0; i < p.size(); ++i) add(i, body_loads_[i]);
  }
  t.timings.liquid += internal::seconds_since(t0);
}

}  // namespace mushy::dem3d
