#pragma once
// Engine3D (template definitions, see engine3d_impl.h): measures, energies, segment pressures.
#include "dem_service/engine3d/engine3d_setup_impl.h"

namespace mushy::dem3d {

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
