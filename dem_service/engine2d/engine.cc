#include "dem_service/engine2d/engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "dem_service/common/fire.h"
#include "dem_service/common/growth_schedule.h"
#include "dem_service/common/quench.h"
#include "dem_service/common/step_budget.h"
#include "dem_service/engine2d/time_step.h"
#include "dem_service/liquid/cavity_flow.h"
#include "dem_service/liquid/cells/flow_laws.h"
#include "support/random.h"

namespace mushy::dem {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Plane strain: a grain is a prism of thickness t and a contact a line of length t, so the
// springs scale with t as the masses, the drag and the wall areas do; every kinematic result is
// then independent of t. The case's stiffnesses are per kStiffnessThickness of slice.
LawParams slice_laws(const EngineParams& p) {
  validate(p);  // first, so a bad thickness is named as such and not as a bad stiffness
  LawParams laws = p.laws;
  const double slices = p.thickness / kStiffnessThickness;
  laws.normal_stiffness *= slices;
  laws.tangential_stiffness *= slices;
  return laws;
}

}  // namespace

// Per-step sums the loops fill.
struct Engine::StepTotals {
  std::uint64_t contacts = 0, wall_contacts = 0;
  double max_overlap = 0.0;
  double wall_force = 0.0;
  // Per interface segment, summed over the steps (null: not wanted, e.g. while packing).
  double* segment_force = nullptr;
  std::size_t segments = 0;
  double dissipation = 0.0;  // W
  std::uint64_t drag_hits = 0;
  GeometryCounters geometry;
  Timings timings;
  double triangulation = 0.0;
};

Engine::Engine(const EngineParams& params)
    : params_(params),
      model_(make_contact_model<2>(params.normal_law, params.tangential_law, slice_laws(params))),
      packing_model_(make_packing_model<2>(params.normal_law, slice_laws(params))),
      method_(params.method),
      pool_(std::make_unique<ThreadPool>(params.threads > 0 ? params.threads
                                                            : ThreadPool::usable_cores())),
      thread_geometry_(pool_->size()),
      thread_drag_hits_(pool_->size()) {
  drag_ = OseenDrag{params_.liquid_viscosity, params_.liquid_density, params_.reynolds_limit,
                    params_.thickness};
}

template <class Fn>
void Engine::with_kernels(Fn&& fn) {
  std::visit(
      [&](const auto& model) {
        if (params_.shape == GrainShape::kEllipse)
          fn(EllipseKernel{}, model);
        else
          fn(DiscKernel{}, model);
      },
      model_);
}

// ---------------------------------------------------------------- forces

// Listed entries per thread below which the loops stay on one thread: a wake-up costs a few
// microseconds, about 64 ellipse pairs. Disc pairs (about 10 ns each) measured slower on two
// threads at every size tried (engine_bench threads/disc: 1.4x slower at 10,000), the adding
// in list order being most of their step: they stay on one thread.
template <class Shape>
constexpr std::size_t kPairsPerThread = 64;
template <>
constexpr std::size_t kPairsPerThread<DiscKernel> = std::numeric_limits<std::size_t>::max() / 4;
constexpr std::size_t kGrainsPerThread = 64;       // drag with the mean-value sum over the wall
constexpr std::size_t kIntegratePerThread = 4096;  // a few ns per grain

// The geometry and law of every listed pair and wall feature, added into the grains in list
// order. On several threads each computes its share of both lists into pair_loads_ and
// wall_loads_ first; on one the loads are added as they come (the same additions in the same
// order, without the buffers' memory traffic).
template <class Shape, class Model>
void Engine::forces(const Model& model, double dt, StepTotals& t, bool check_overlap) {
  const auto t0 = Clock::now();
  auto& pairs = neighbours_.pairs();
  auto& walls = neighbours_.walls();
  const unsigned use = pool_->chunks(pairs.size() + walls.size(), kPairsPerThread<Shape>);
  if (use == 1) {
    for (PairEntry& e : pairs)
      add_pair_load(e, pair_load<Shape>(model, dt, e, t.geometry), t, check_overlap);
    for (WallEntry& w : walls) add_wall_load(w, wall_load<Shape>(model, dt, w), t, check_overlap);
    t.timings.contact += seconds_since(t0);
    return;
  }
  pair_loads_.resize(pairs.size());
  wall_loads_.resize(walls.size());
  for (auto& g : thread_geometry_) g = {};
  pool_->for_each_chunk(use, [&](unsigned k) {
    const std::size_t pb = ThreadPool::chunk_begin(pairs.size(), use, k);
    const std::size_t pe = ThreadPool::chunk_begin(pairs.size(), use, k + 1);
    for (std::size_t n = pb; n < pe; ++n)
      pair_loads_[n] = pair_load<Shape>(model, dt, pairs[n], thread_geometry_[k]);
    const std::size_t wb = ThreadPool::chunk_begin(walls.size(), use, k);
    const std::size_t we = ThreadPool::chunk_begin(walls.size(), use, k + 1);
    for (std::size_t n = wb; n < we; ++n) wall_loads_[n] = wall_load<Shape>(model, dt, walls[n]);
  });
  for (const auto& g : thread_geometry_) t.geometry += g;
  for (std::size_t n = 0; n < pairs.size(); ++n)
    add_pair_load(pairs[n], pair_loads_[n], t, check_overlap);
  for (std::size_t n = 0; n < walls.size(); ++n)
    add_wall_load(walls[n], wall_loads_[n], t, check_overlap);
  t.timings.contact += seconds_since(t0);
}

[[gnu::always_inline]] inline void Engine::add_pair_load(const PairEntry& e, const PairLoad& l,
                                                         StepTotals& t, bool check_overlap) {
  if (!l.touching) return;
  Particles& p = particles_;
  {
    const std::size_t i = e.i, j = e.j;
    p.fx[j] += l.force.x;
    p.fy[j] += l.force.y;
    p.fx[i] -= l.force.x;
    p.fy[i] -= l.force.y;
    p.torque[j] += l.torque_j;  // [2.5]
    p.torque[i] -= l.torque_i;
    ++t.contacts;
    t.dissipation += l.dissipation;
    t.max_overlap = std::max(t.max_overlap, l.overlap_ratio);
    if (check_overlap && l.overlap_ratio > params_.max_overlap) {
      std::ostringstream m;
      m << "grains " << i << " and " << j << " overlap by " << l.overlap_ratio
        << " of their minor semi-axis at t = " << time_
        << " s (limit time.max_overlap = " << params_.max_overlap
        << "): the time step is too large for the stiffness, or the stroke too fast for the mass "
           "scaling";
      throw NumericalError(m.str());
    }
  }
}

// One listed pair: its contact history (e) is its own, so pairs run on any thread.
// Inlined into the loops: as a call, the step of 500 discs took 20 % longer (engine_bench).
template <class Shape, class Model>
[[gnu::always_inline]] inline PairLoad Engine::pair_load(const Model& model, double dt,
                                                         PairEntry& e,
                                                         GeometryCounters& geometry) const {
  const Particles& p = particles_;
  const std::size_t i = e.i, j = e.j;
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  const double reach = p.a[i] + p.a[j];
  if (dx * dx + dy * dy >= reach * reach) {
    e.touching = false;
    e.gamma = 0.0;
    e.warm = std::nan("");
    return {};
  }
  const Contact2D c = Shape::pair(p, i, j, method_, params_.geometry, &e.warm, geometry);
  if (!c.touching) {
    e.touching = false;
    e.gamma = 0.0;
    return {};
  }
  e.touching = true;
  const Vec2 ri = c.point - Vec2{p.x[i], p.y[i]}, rj = c.point - Vec2{p.x[j], p.y[j]};
  const Vec2 vi = Vec2{p.vx[i], p.vy[i]} + perp(ri) * p.omega[i];
  const Vec2 vj = Vec2{p.vx[j], p.vy[j]} + perp(rj) * p.omega[j];
  const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  const ContactLoad load = model.evaluate(c, {vj - vi, m_eff, params_.friction, dt}, e.gamma);
  return {load.force,
          cross(ri, load.force),
          cross(rj, load.force),
          load.dissipation,
          c.overlap / std::min(p.b[i], p.b[j]),
          true};
}

[[gnu::always_inline]] inline void Engine::add_wall_load(const WallEntry& w, const WallLoad& l,
                                                         StepTotals& t, bool check_overlap) {
  if (!l.touching) return;
  Particles& p = particles_;
  {
    const std::size_t g = w.grain;
    p.fx[g] += l.force.x;
    p.fy[g] += l.force.y;
    p.torque[g] += l.torque;
    ++t.wall_contacts;
    t.wall_force += l.normal_force;
    if (double* f = t.segment_force) {
      if (w.kind == WallKind::kEdge) {
        f[w.feature] += l.normal_force;
      } else if (w.kind == WallKind::kVertex) {
        // Corner s ends segment s − 1 and starts segment s: half to each.
        const double half = 0.5 * l.normal_force;
        f[w.feature] += half;
        f[(w.feature + t.segments - 1) % t.segments] += half;
      }
    }
    t.dissipation += l.dissipation;
    t.max_overlap = std::max(t.max_overlap, l.overlap_ratio);
    if (check_overlap && l.overlap_ratio > params_.max_overlap) {
      std::ostringstream m;
      m << "grain " << g << " overlaps the interface by " << l.overlap_ratio
        << " of its minor semi-axis at t = " << time_
        << " s (limit time.max_overlap = " << params_.max_overlap
        << "): the time step or the stroke speed is too large";
      throw NumericalError(m.str());
    }
  }
}

template <class Shape, class Model>
[[gnu::always_inline]] inline WallLoad Engine::wall_load(const Model& model, double dt,
                                                         WallEntry& w) const {
  const Particles& p = particles_;
  const std::size_t g = w.grain;
  Contact2D c;
  Vec2 vw;
  switch (w.kind) {
    case WallKind::kEdge:
      c = Shape::segment(p, g, wall_.edge_start(w.feature), wall_.edge_end(w.feature),
                         wall_.inward_normal(w.feature));
      break;
    case WallKind::kVertex:
      c = Shape::vertex(p, g, wall_.node(w.feature));
      break;
    case WallKind::kPlane:
      c = Shape::line(p, g, dies_.point(w.feature), dies_.inward_normal(w.feature));
      break;
  }
  if (!c.touching) {
    w.touching = false;
    w.gamma = 0.0;
    return {};
  }
  w.touching = true;
  const Vec2 r = c.point - Vec2{p.x[g], p.y[g]};
  const Vec2 vg = Vec2{p.vx[g], p.vy[g]} + perp(r) * p.omega[g];
  switch (w.kind) {
    case WallKind::kEdge:
      vw = wall_.edge_velocity(w.feature, c.point);
      break;
    case WallKind::kVertex:
      vw = wall_.node_velocity(w.feature);
      break;
    case WallKind::kPlane:
      vw = dies_.velocity(w.feature);
      break;
  }
  const ContactLoad load =
      model.evaluate(c, {vg - vw, p.mass[g], params_.wall_friction, dt}, w.gamma);
  return {load.force,       cross(r, load.force), load.normal_force,
          load.dissipation, c.overlap / p.b[g],   true};
}

template <class Shape>
void Engine::drag(StepTotals& t) {
  const auto t0 = Clock::now();
  Particles& p = particles_;
  const bool flow = params_.liquid_follows_cavity && polygon_active_ && wall_.moving();
  // [2.6] on the grain's velocity relative to the liquid, which moves with the cavity.
  const auto load = [&](std::size_t i, std::uint64_t* hits) -> DragLoad {
    const Vec2 grain{p.vx[i], p.vy[i]};
    const Vec2 v = flow ? grain - liquid::mean_value_velocity(wall_.nodes(), wall_.velocities(),
                                                              {p.x[i], p.y[i]})
                        : grain;
    const double speed = norm(v);
    if (!(speed > 0.0)) return {};
    const double width = Shape::width_across(p, i, v / speed);
    const Vec2 f = drag_.force(v, p.a[i], width, hits);  // [2.6]
    return {f, dot(f, grain), true};
  };
  const auto add = [&](std::size_t i, const DragLoad& l) {
    if (!l.active) return;
    p.fx[i] += l.force.x;
    p.fy[i] += l.force.y;
    t.dissipation -= l.power;  // the work drag takes from the grains
  };
  const unsigned use = pool_->chunks(p.size(), flow ? kGrainsPerThread : kIntegratePerThread);
  if (use == 1) {
    for (std::size_t i = 0; i < p.size(); ++i) add(i, load(i, &t.drag_hits));
  } else {
    drag_loads_.resize(p.size());
    std::fill(thread_drag_hits_.begin(), thread_drag_hits_.end(), 0);
    pool_->for_each_chunk(use, [&](unsigned k) {
      const std::size_t e = ThreadPool::chunk_begin(p.size(), use, k + 1);
      for (std::size_t i = ThreadPool::chunk_begin(p.size(), use, k); i < e; ++i)
        drag_loads_[i] = load(i, &thread_drag_hits_[k]);
    });
    for (const auto h : thread_drag_hits_) t.drag_hits += h;
    for (std::size_t i = 0; i < p.size(); ++i) add(i, drag_loads_[i]);
  }
  t.timings.liquid += seconds_since(t0);
}

template <class Shape, class Model>
void Engine::step(const Model& model, double dt, StepTotals& t, bool check_overlap) {
  auto t0 = Clock::now();
  time_ += dt;
  if (polygon_active_) wall_.move_to(time_);
  dies_.move_to(time_);
  const double wall_moved = std::max(polygon_active_ ? wall_.displacement_since_mark() : 0.0,
                                     dies_.displacement_since_mark());
  if (neighbours_.needs_rebuild(particles_, wall_moved)) rebuild_neighbours();
  particles_.clear_loads();
  t.timings.neighbour += seconds_since(t0);
  forces<Shape>(model, dt, t, check_overlap);
  // A stiff drag on the packing's fictitious velocities would hold the grains at their terminal
  // speed, where the net force vanishes and the packing looks balanced with deep overlaps (seen:
  // 0.81 minor semi-axes at 1e6 Pa s, mass scaling 1): the packing balances the contacts alone.
  if (params_.liquid == LiquidKind::kDrag && !(packing_ && stiff_drag_)) drag<Shape>(t);
  if (cells_) liquid_cells(dt, t);

  // Symplectic Euler: velocities from the loads at the start of the step, then positions.
  t0 = Clock::now();
  Particles& p = particles_;
  pool_->parallel_for(p.size(), kIntegratePerThread, [&](std::size_t b, std::size_t e, unsigned) {
    for (std::size_t i = b; i < e; ++i) {
      p.vx[i] += p.fx[i] / p.mass[i] * dt;
      p.vy[i] += p.fy[i] / p.mass[i] * dt;
      p.omega[i] += p.torque[i] / p.inertia[i] * dt;
      p.x[i] += p.vx[i] * dt;
      p.y[i] += p.vy[i] * dt;
      p.angle[i] += p.omega[i] * dt;
    }
  });
  t.timings.integrate += seconds_since(t0);
}

void Engine::rebuild_neighbours() {
  // A non-finite centre would size the cell grid from NaN (a length_error, an INTERNAL failure):
  // name it as the numerical failure it is.
  check_finite("at a neighbour-list rebuild");
  neighbours_.build(particles_, polygon_active_ ? &wall_ : nullptr, dies_,
                    params_.neighbour_skin * r_);
  wall_.mark();
  dies_.mark();
}

// Liquid cells [5.4–5.7]: the pressure of the Delaunay cells pushes each grain, the liquid
// drags it [5.5] and resists its spin [5.6].
void Engine::liquid_cells(double dt, StepTotals& t) {
  const auto t0 = Clock::now();
  Particles& p = particles_;
  const std::size_t n = p.size();
  centres_.resize(n);
  velocities_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    centres_[i] = {p.x[i], p.y[i]};
    velocities_[i] = {p.vx[i], p.vy[i]};
  }
  cells_->update(centres_, p.b, velocities_, dt);
  const auto& loads = cells_->loads();
  const auto& lp = cells_->parameters();
  for (const double pressure : cells_->cells().pressure)
    if (!std::isfinite(pressure)) {
      std::ostringstream m;
      m << "a liquid cell's pressure is not finite at t = " << time_
        << " s: the liquid response is too stiff for the time step (liquid.bulk_modulus)";
      throw NumericalError(m.str());
    }
  // liquid.flow = cells: [5.5] on the velocity relative to the liquid moving with the cells.
  const std::vector<Vec2>* u = nullptr;
  if (params_.liquid_follows_cells) u = &cell_flow_.compute(cells_->cells(), centres_, velocities_);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 drag = u ? liquid::drag_force_2d(lp, p.b[i], velocities_[i] - (*u)[i], nullptr)
                        : loads.drag_force[i];
    const Vec2 f = loads.pressure_force[i] + drag;
    p.fx[i] += f.x;
    p.fy[i] += f.y;
    const double m = liquid::viscous_moment_2d(lp, p.b[i], p.omega[i]);
    p.torque[i] += m;
    t.dissipation -= dot(drag, velocities_[i]) + m * p.omega[i];
  }
  t.triangulation += cells_->stats().triangulation_seconds;
  t.timings.liquid += seconds_since(t0);
}

void Engine::check_finite(const char* where) const {
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p.x[i] + p.y[i] + p.angle[i] + p.vx[i] + p.vy[i] + p.omega[i])) {
      std::ostringstream m;
      m << "grain " << i << " has a non-finite state (NaN or infinity) " << where
        << " at t = " << time_ << " s";
      throw NumericalError(m.str());
    }
}

// ---------------------------------------------------------------- setup

void Engine::set_masses() {
  Particles& p = particles_;
  const double s = params_.mass_scaling;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double area = params_.shape == GrainShape::kEllipse
                            ? EllipseKernel::area(full_a_[i], full_b_[i])
                            : DiscKernel::area(full_a_[i], full_b_[i]);
    p.mass[i] = params_.density * area * params_.thickness * s;
    p.inertia[i] = params_.shape == GrainShape::kEllipse
                       ? EllipseKernel::inertia(p.mass[i], full_a_[i], full_b_[i])
                       : DiscKernel::inertia(p.mass[i], full_a_[i], full_b_[i]);
  }
}

void Engine::choose_time_step() {
  double k = std::visit(
      [](const auto& m) { return std::max(m.normal_stiffness(), m.tangential_stiffness()); },
      model_);
  // The liquid cells' bulk response acts as one more spring per grain, bounded by the floor
  // of the cells' reference liquid (cells/liquid_parameters.h): K · thickness / (2 · fraction).
  if (params_.liquid == LiquidKind::kCellsVolume)
    k += params_.bulk_modulus * params_.thickness /
         (2.0 * liquid::LiquidParameters{}.min_reference_fraction);
  const double zeta =
      std::max(params_.laws.normal_damping_ratio, params_.laws.tangential_damping_ratio);
  const CriticalStep springs = dem::critical_time_step(particles_, k, zeta);
  dt_critical_ = springs.dt;
  const double lightest = *std::min_element(particles_.mass.begin(), particles_.mass.end());
  // The drag [2.6] is a dashpot on each grain's own velocity: its ratio c_max / (2 m ω) for the
  // lightest grain joins the contacts' (alone, the bound tends to 2 m / c_max). A drag too stiff
  // for the step (a high liquid.viscosity with little mass scaling) so shortens the step instead
  // of blowing the packing up. Below 1e-6 it would move the bound by less than a millionth (the
  // shipped cases: about 1e-14) and is left out, so their steps stay bit for bit.
  if (params_.liquid == LiquidKind::kDrag && springs.omega > 0.0) {
    const double zeta_drag = drag_.max_coefficient() / (2.0 * lightest * springs.omega);
    stiff_drag_ = zeta_drag > 1e-6;
    if (stiff_drag_) {
      const double z = zeta + zeta_drag;
      dt_critical_ = 2.0 / springs.omega * (std::sqrt(1.0 + z * z) - z);
    }
  }
  dt_ = chosen_time_step(params_.time_step, params_.safety, dt_critical_, 2.0 * k, lightest);
}

void Engine::place(const Particles& grains, const std::vector<Vec2>& cavity) {
  particles_ = grains;
  const std::size_t n = particles_.size();
  for (auto* f :
       {&particles_.fx, &particles_.fy, &particles_.torque, &particles_.mass, &particles_.inertia})
    f->assign(n, 0.0);
  for (auto* f : {&particles_.vx, &particles_.vy, &particles_.omega})
    if (f->size() != n) f->assign(n, 0.0);
  full_a_ = particles_.a;
  full_b_ = particles_.b;
  r_ = n ? *std::min_element(full_b_.begin(), full_b_.end()) : 0.0;
  wall_ = WallPolygon(cavity);
  set_masses();
  choose_time_step();
  neighbours_ = NeighbourList{};
  rebuild_neighbours();
}

double Engine::residual_force() const {
  const double k = packing_model_.normal.stiffness;
  double worst = 0.0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    worst = std::max(worst, std::hypot(particles_.fx[i], particles_.fy[i]) / (k * particles_.b[i]));
  return worst;
}

// FIRE (common/fire.h) over the grains' two velocities and spin.
template <class Shape>
std::uint64_t Engine::relax_fire(double scale, double tolerance, std::uint64_t max_steps,
                                 double& residual) {
  Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.a[i] = full_a_[i] * scale;
    p.b[i] = full_b_[i] * scale;
    p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
  }
  Fire fire(0.1 * dt_critical_, 0.5 * dt_critical_);
  StepTotals t;
  std::uint64_t n = 0;
  while (n < max_steps) {
    step<Shape>(packing_model_, fire.dt(), t, false);
    ++n;
    if (n % 64 == 0) check_finite("during packing");
    residual = residual_force();
    if (residual < tolerance) break;
    FirePowers s;
    for (std::size_t i = 0; i < p.size(); ++i) {
      s.power += p.fx[i] * p.vx[i] + p.fy[i] * p.vy[i] + p.torque[i] * p.omega[i];
      s.v2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
      s.f2 += p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
      s.w2 += p.omega[i] * p.omega[i];
      s.m2 += p.torque[i] * p.torque[i];
    }
    fire.update(
        s,
        [&](double keep, double sv, double sw) {
          for (std::size_t i = 0; i < p.size(); ++i) {
            p.vx[i] = keep * p.vx[i] + sv * p.fx[i];
            p.vy[i] = keep * p.vy[i] + sv * p.fy[i];
            p.omega[i] = keep * p.omega[i] + sw * p.torque[i];
          }
        },
        [&] {
          for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
        });
  }
  return n;
}

// The thesis's relaxation (common/quench.h).
template <class Shape>
std::uint64_t Engine::relax_quench(double tolerance, std::uint64_t max_steps, double& residual) {
  Particles& p = particles_;
  StepTotals t;
  return relax_quenching(
      params_.quench_interval, tolerance, max_steps,
      [&] { step<Shape>(packing_model_, dt_, t, false); },
      [&] {
        check_finite("during packing");
        return residual_force();
      },
      [&] {
        for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
      },
      residual);
}

PackingResult Engine::pack(const std::vector<Vec2>& cavity, const ProgressFn& progress) {
  const auto t0 = Clock::now();
  wall_ = WallPolygon(cavity);
  const double scale0 =
      params_.packing == PackingMethod::kGrowRelax ? params_.packing_initial_scale : 1.0;
  place(random_disposition(scale0), cavity);

  PackingResult result;
  double residual = 0.0;
  result.steps = relax_packing(scale0, progress, residual);
  check_packed_inside();
  end_packing();
  const Measures2D m = measure();
  neighbours_.clear_history();
  time_ = 0.0;

  result.set_packed(m, residual, params_.packing_force_tolerance);
  result.minor_semi_axis = r_;
  result.time_step = dt_;
  result.critical_time_step = dt_critical_;
  result.wall_time = seconds_since(t0);
  return result;
}

// Centres uniformly in the cavity (wall_), at least a (scaled) minor semi-axis inside its wall;
// overlaps between grains are allowed, as in the thesis. Sets the minor semi-axis r_.
Particles Engine::random_disposition(double scale0) {
  const double area = wall_.area();
  const std::uint32_t n = params_.count;
  const double alpha = params_.aspect_ratio;
  // ψ A = n π α r²
  r_ = std::sqrt(params_.solid_fraction * area / (n * std::numbers::pi * alpha));

  Particles grains;
  grains.resize(n);
  Random rng(params_.seed);
  Vec2 lo, hi;
  wall_.bounds(lo, hi);
  std::uint64_t tries = 0;
  for (std::uint32_t i = 0; i < n;) {
    if (++tries > 1000ull * n + 100000ull)
      throw std::invalid_argument(
          "could not place grains inside the cavity: is it too small for "
          "grains of minor semi-axis " +
          fmt(r_) + " m?");
    const Vec2 c{rng.uniform(lo.x, hi.x), rng.uniform(lo.y, hi.y)};
    if (!wall_.contains(c)) continue;
    bool clear = true;
    for (std::size_t e = 0; e < wall_.size() && clear; ++e) {
      const Vec2 a = wall_.edge_start(e), d = wall_.edge_end(e) - a;
      const double s = std::clamp(dot(c - a, d) / norm2(d), 0.0, 1.0);
      clear = norm(c - (a + d * s)) >= r_ * scale0;
    }
    if (!clear) continue;
    grains.x[i] = c.x;
    grains.y[i] = c.y;
    grains.angle[i] = rng.uniform(0.0, std::numbers::pi);
    grains.a[i] = alpha * r_;
    grains.b[i] = r_;
    ++i;
  }
  return grains;
}

// The packing's relaxation by packing.method; returns its steps.
std::uint64_t Engine::relax_packing(double scale0, const ProgressFn& progress, double& residual) {
  std::uint64_t steps = 0;
  // Packing passes through deep overlaps, where the thesis's iteration fails by design: relax
  // with the robust method, then hand the stroke the case's own.
  method_ = PairMethod::kPerramWertheim;
  packing_ = true;
  const std::uint64_t budget = params_.packing_max_steps;
  with_kernels([&](auto kernel, const auto&) {
    using Shape = decltype(kernel);
    if (params_.packing == PackingMethod::kGrowRelax) {
      steps = relax_growing(
          scale0, params_.packing_stages, params_.packing_force_tolerance, budget, progress,
          [&](double s, double tol, std::uint64_t share, double& res) {
            return relax_fire<Shape>(s, tol, share, res);
          },
          residual);
    } else {
      steps = relax_quench<Shape>(params_.packing_force_tolerance, budget, residual);
    }
  });
  method_ = params_.method;
  packing_ = false;
  return steps;
}

// A relaxation that pushed grains through the cavity's wall leaves them outside, out of contact,
// and so looks converged with little overlap; the stroke would then find them "3.7 minor
// semi-axes into the wall" at its first step. Seen at grains.solid_fraction = 87 % with 300 and
// 500 grains (issue 14). One path out is a corner of the cavity, where a deep overlap carries a
// grain's deepest point past the end of both edges and neither pushes back; there is another,
// not yet found (docs/accuracy.md). Refused here, naming the keys.
void Engine::check_packed_inside() const {
  const Particles& p = particles_;
  std::size_t outside = 0, first = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!wall_.contains({p.x[i], p.y[i]}) && outside++ == 0) first = i;
  if (outside == 0) return;
  // random-relax (full size at once) pushes grains out even at 50 % (16 grains); grow-relax only
  // at high fractions with many grains.
  const bool grow = params_.packing == PackingMethod::kGrowRelax;
  std::ostringstream m;
  m << "packing: " << outside << " of " << p.size() << " grains ended outside the cavity (grain "
    << first << " at x = " << p.x[first] * 1e3 << " mm, y = " << p.y[first] * 1e3
    << " mm): packing.method = " << (grow ? "grow-relax" : "random-relax")
    << " pushed them out through the wall at grains.solid_fraction = "
    << params_.solid_fraction * 100 << " % with grains.aspect_ratio = " << params_.aspect_ratio
    << " and grains.count = " << p.size() << "; "
    << (grow ? "lower grains.solid_fraction" : "use packing.method = grow-relax")
    << " (this packing is not a valid start)";
  throw NumericalError(m.str());
}

// From the relaxed packing to the stroke's start: full-size grains at rest, the billet's dies
// for its outline, the liquid cells, fresh neighbour lists.
void Engine::end_packing() {
  Particles& p = particles_;
  p.a = full_a_;
  p.b = full_b_;
  for (std::size_t i = 0; i < p.size(); ++i) p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
  if (params_.scene == SceneKind::kBillet) {
    // The packing outline's sides go; the dies stay where its bottom and top were.
    Vec2 lo, hi;
    wall_.bounds(lo, hi);
    dies_ = DiePlanes(lo.y, hi.y);
    polygon_active_ = false;
  }
  if (params_.liquid == LiquidKind::kCells || params_.liquid == LiquidKind::kCellsVolume)
    cells_ = std::make_unique<liquid::LiquidCells2D>(liquid_parameters());
  rebuild_neighbours();
}

liquid::LiquidParameters Engine::liquid_parameters() const {
  liquid::LiquidParameters lp;
  lp.viscosity = params_.liquid_viscosity;
  lp.density = params_.liquid_density;
  lp.reynolds_limit = params_.reynolds_limit;
  lp.min_angle_deg = params_.min_angle;
  lp.max_angle_deg = params_.max_angle;
  lp.free_surface = params_.alpha_shape_surface ? liquid::FreeSurfaceMethod::kAlphaShape
                                                : liquid::FreeSurfaceMethod::kDegenerateFloodFill;
  lp.alpha_radius_factor = params_.alpha_radius_factor;
  lp.atmospheric_pressure = params_.atmospheric_pressure;
  lp.pressure_time = params_.pressure_time;
  lp.model = params_.liquid == LiquidKind::kCellsVolume ? liquid::PressureModel::kVolumeConstancy
                                                        : liquid::PressureModel::kThesis;
  lp.bulk_modulus = params_.bulk_modulus;
  lp.thickness = params_.thickness;
  return lp;
}

// ---------------------------------------------------------------- stroke

IncrementStats Engine::advance(const std::vector<Vec2>& target, double duration,
                               const ProgressFn& progress) {
  if (!polygon_active_)
    throw std::invalid_argument("this scene has no interface polygon: the dies drive it");
  // The DEM clock may run faster than the FEM's (time scaling): the same interface motion in
  // a shorter time.
  const double span = duration / params_.time_scaling;
  wall_.begin_motion(target, time_, span);
  return run_motion(span, progress);
}

IncrementStats Engine::advance_dies(double lower, double upper, double duration,
                                    const ProgressFn& progress) {
  if (dies_.empty()) throw std::invalid_argument("this scene has no dies: the interface drives it");
  if (!(upper > lower)) throw std::invalid_argument("the upper die must stay above the lower one");
  const double span = duration / params_.time_scaling;
  dies_.begin_motion(lower, upper, time_, span);
  return run_motion(span, progress);
}

IncrementStats Engine::run_motion(double span, const ProgressFn& progress) {
  const auto t0 = Clock::now();
  const std::uint64_t steps = increment_steps(span, dt_);
  const double dt = span / static_cast<double>(steps);
  IncrementStats s;
  s.steps = steps;
  s.time_step = dt;
  StepTotals t;
  double wall_force_sum = 0.0;
  if (polygon_active_) {
    segment_force_.assign(wall_.size(), 0.0);
    t.segment_force = segment_force_.data();
    t.segments = segment_force_.size();
  }
  with_kernels([&](auto kernel, const auto& model) {
    using Shape = decltype(kernel);
    for (std::uint64_t k = 0; k < steps; ++k) {
      t.wall_force = 0.0;
      step<Shape>(model, dt, t, true);
      wall_force_sum += t.wall_force;
      s.dissipated += t.dissipation * dt;
      t.dissipation = 0.0;
      if ((k & 255) == 255) {
        check_finite("during the stroke");
        if (progress) progress("stroke", static_cast<double>(k + 1) / steps);
      }
    }
  });
  if (polygon_active_) wall_.end_motion();
  if (!dies_.empty()) dies_.end_motion();
  check_finite("at the end of an increment");
  s.max_overlap = t.max_overlap;
  s.mean_wall_force = steps ? wall_force_sum / static_cast<double>(steps) : 0.0;
  if (polygon_active_) {
    s.segment_force = segment_force_;
    if (steps)
      for (double& f : s.segment_force) f /= static_cast<double>(steps);
  }
  s.geometry = t.geometry;
  s.drag_guard_hits = t.drag_hits;
  s.timings = t.timings;
  s.triangulation_time = t.triangulation;
  s.timings.total = seconds_since(t0);
  return s;
}

IncrementStats Engine::run(std::uint64_t n) {
  const auto t0 = Clock::now();
  IncrementStats s;
  s.steps = n;
  s.time_step = dt_;
  StepTotals t;
  with_kernels([&](auto kernel, const auto& model) {
    using Shape = decltype(kernel);
    for (std::uint64_t k = 0; k < n; ++k) {
      step<Shape>(model, dt_, t, true);
      s.dissipated += t.dissipation * dt_;
      t.dissipation = 0.0;
    }
  });
  check_finite("after run()");
  s.max_overlap = t.max_overlap;
  s.geometry = t.geometry;
  s.drag_guard_hits = t.drag_hits;
  s.timings = t.timings;
  s.timings.total = seconds_since(t0);
  return s;
}

}  // namespace mushy::dem
