// Engine: the measures of the state now (alignment, crop, energies, contacts) and the
// interface pressures of an increment.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem_service/engine2d/engine.h"

namespace mushy::dem {

std::vector<double> Engine::segment_pressure(const IncrementStats& stats) const {
  std::vector<double> p(stats.segment_force.size(), 0.0);
  if (!polygon_active_ || p.size() != wall_.size()) return {};
  for (std::size_t e = 0; e < p.size(); ++e) {
    const double area = norm(wall_.edge_end(e) - wall_.edge_start(e)) * params_.thickness;
    p[e] = area > 0.0 ? stats.segment_force[e] / area : 0.0;
  }
  return p;
}

// ---------------------------------------------------------------- measures

Contact2D Engine::pair_geometry(const PairEntry& e) const {
  GeometryCounters unused;
  double warm = e.warm;
  return params_.shape == GrainShape::kEllipse
             ? EllipseKernel::pair(particles_, e.i, e.j, params_.method, params_.geometry, &warm,
                                   unused)
             : DiscKernel::pair(particles_, e.i, e.j, params_.method, params_.geometry, &warm,
                                unused);
}

Contact2D Engine::wall_geometry(const WallEntry& w) const {
  const Particles& p = particles_;
  const bool ellipse = params_.shape == GrainShape::kEllipse;
  switch (w.kind) {
    case WallKind::kVertex:
      return ellipse ? EllipseKernel::vertex(p, w.grain, wall_.node(w.feature))
                     : DiscKernel::vertex(p, w.grain, wall_.node(w.feature));
    case WallKind::kPlane: {
      const Vec2 q = dies_.point(w.feature), n = dies_.inward_normal(w.feature);
      return ellipse ? EllipseKernel::line(p, w.grain, q, n) : DiscKernel::line(p, w.grain, q, n);
    }
    case WallKind::kEdge:
      break;
  }
  const Vec2 a = wall_.edge_start(w.feature), b = wall_.edge_end(w.feature);
  const Vec2 n = wall_.inward_normal(w.feature);
  return ellipse ? EllipseKernel::segment(p, w.grain, a, b, n)
                 : DiscKernel::segment(p, w.grain, a, b, n);
}

double Engine::elastic_energy() const {
  // Re-evaluate the stored springs: normal from the current overlaps, tangential from γ.
  return std::visit(
      [&](const auto& model) {
        double e = 0.0;
        for (const PairEntry& pe : neighbours_.pairs())
          if (pe.touching)
            if (const Contact2D c = pair_geometry(pe); c.touching)
              e += model.normal.energy(c.overlap) + model.tangential.energy(pe.gamma);
        for (const WallEntry& w : neighbours_.walls())
          if (w.touching)
            if (const Contact2D c = wall_geometry(w); c.touching)
              e += model.normal.energy(c.overlap) + model.tangential.energy(w.gamma);
        return e;
      },
      model_);
}

double Engine::total_energy() const {
  double k = 0.0;
  const Particles& p = particles_;
  for (std::size_t i = 0; i < p.size(); ++i)
    k += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
         0.5 * p.inertia[i] * p.omega[i] * p.omega[i];
  return k + elastic_energy();
}

Measures2D Engine::measure() const {
  Measures2D m;
  const Particles& p = particles_;
  m.alignment = alignment(p);
  Vec2 lo, hi;
  if (polygon_active_) {
    m.cavity_area = wall_.area();
    m.perimeter = wall_.perimeter();
    wall_.bounds(lo, hi);
    m.crop = largest_inscribed_rectangle(wall_.nodes(), params_.crop_samples);
    m.crop_loss = crop_loss(m.cavity_area, m.crop);
  } else {
    // A billet between dies: the magnet is what the grains and their liquid occupy.
    lo = {p.size() ? p.x[0] : 0.0, dies_.lower()};
    hi = {lo.x, dies_.upper()};
    for (std::size_t i = 0; i < p.size(); ++i) {
      lo.x = std::min(lo.x, p.x[i] - p.a[i]);
      hi.x = std::max(hi.x, p.x[i] + p.a[i]);
    }
    m.cavity_area = cells_ && cells_->totals().billet_volume > 0.0 ? cells_->totals().billet_volume
                                                                   : (hi.x - lo.x) * (hi.y - lo.y);
    m.perimeter = 2.0 * (hi.x - lo.x);
    m.crop = {lo, lo};
    m.crop_loss = std::nan("");
  }
  m.grid = alignment_grid(p, params_.grid_nx, params_.grid_ny, lo, hi);
  double sum = 0.0, grain_area = 0.0;
  std::size_t inside = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    grain_area += std::numbers::pi * p.a[i] * p.b[i];
    if (m.crop.contains({p.x[i], p.y[i]})) {
      sum += sin_phi(p.angle[i]);
      ++inside;
    }
  }
  m.alignment_cropped = inside ? sum / inside : std::nan("");  // [3.3]
  m.solid_fraction = grain_area / m.cavity_area;
  for (std::size_t i = 0; i < p.size(); ++i)
    m.kinetic_energy += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
                        0.5 * p.inertia[i] * p.omega[i] * p.omega[i];
  m.elastic_energy = elastic_energy();

  // Contacts and overlaps at this instant, from the geometry (not from the last step's flags,
  // so a freshly packed state is measured correctly).
  double overlap_sum = 0.0;
  std::size_t touching = 0;
  for (const PairEntry& e : neighbours_.pairs()) {
    const Contact2D c = pair_geometry(e);
    if (!c.touching) continue;
    const double ratio = c.overlap / std::min(p.b[e.i], p.b[e.j]);
    overlap_sum += ratio;
    m.max_overlap = std::max(m.max_overlap, ratio);
    ++touching;
  }
  m.contacts = static_cast<std::uint32_t>(touching);
  const double k = std::visit([](const auto& model) { return model.normal.stiffness; }, model_);
  for (const WallEntry& w : neighbours_.walls()) {
    const Contact2D c = wall_geometry(w);
    if (!c.touching) continue;
    ++m.wall_contacts;
    m.max_overlap = std::max(m.max_overlap, c.overlap / p.b[w.grain]);
    m.interface_force += k * c.overlap;
  }
  m.mean_overlap = touching ? overlap_sum / touching : 0.0;
  return m;
}

}  // namespace mushy::dem
