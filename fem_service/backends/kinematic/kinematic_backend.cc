#include "fem_service/backends/kinematic/kinematic_backend.h"

#include <cmath>
#include <stdexcept>

namespace mushy::fem {

struct KinematicBackend::Saved : State {
  std::uint32_t increment = 0;
};

v1::InterfaceState KinematicBackend::setup(const v1::FemSetup& s) {
  const auto& g = s.geometry();
  const auto& k = s.kinematic();
  const auto& st = s.stroke();
  if (g.dimension() != v1::DIMENSION_PLANE_STRAIN)
    throw std::invalid_argument(
        "geometry.dimension: the kinematic backend supports plane-strain only");
  if (!(g.magnet_width() > 0.0) || !(g.magnet_height() > 0.0) || !(g.thickness() > 0.0))
    throw std::invalid_argument(
        "geometry.magnet_width, magnet_height and thickness must be positive");
  if (!(st.final_reduction() > 0.0 && st.final_reduction() <= 0.9))
    throw std::invalid_argument("stroke.final_reduction must be in (0 %, 90 %]");
  if (!(st.die_speed() > 0.0)) throw std::invalid_argument("stroke.die_speed must be positive");
  if (st.increments() < 1) throw std::invalid_argument("stroke.increments must be at least 1");
  if (!(k.barrelling() >= 0.0 && k.barrelling() <= 1.0))
    throw std::invalid_argument("fem.barrelling must be in [0, 1]");
  if (k.nodes_per_side() < 1) throw std::invalid_argument("fem.nodes_per_side must be >= 1");
  setup_ = s;

  // Bottom (left to right), right side (up), top (right to left), left side (down).
  const double w = g.magnet_width(), h = g.magnet_height();
  const int n = static_cast<int>(k.nodes_per_side());
  const Vec2 corners[4] = {{-w / 2, 0}, {w / 2, 0}, {w / 2, h}, {-w / 2, h}};
  reference_.clear();
  for (int side = 0; side < 4; ++side)
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / n;
      reference_.push_back(corners[side] + (corners[(side + 1) % 4] - corners[side]) * t);
    }
  increment_ = 0;
  return state_at(0, 0.0);
}

v1::InterfaceState KinematicBackend::state_at(std::uint32_t increment, double r) const {
  const auto& g = setup_.geometry();
  const double h0 = g.magnet_height();
  const double q = 1.0 / (1.0 - r);
  const double c = setup_.kinematic().barrelling() * (q - 1.0);
  const double lambda = q / (1.0 + 2.0 * c / 3.0);
  v1::InterfaceState s;
  s.set_increment(increment);
  s.set_reduction(r);
  s.set_time(r * h0 / setup_.stroke().die_speed());
  s.set_dimension_nodes(2);
  double area2 = 0.0;
  std::vector<Vec2> nodes;
  nodes.reserve(reference_.size());
  for (const Vec2 X : reference_) {
    const double sy = 2.0 * X.y / h0 - 1.0;
    nodes.push_back({X.x * lambda * (1.0 + c * (1.0 - sy * sy)), X.y / q});
  }
  const auto m = static_cast<std::uint32_t>(nodes.size());
  for (std::uint32_t i = 0; i < m; ++i) {
    s.add_coords(nodes[i].x);
    s.add_coords(nodes[i].y);
    s.add_segments(i);
    s.add_segments((i + 1) % m);
    area2 += cross(nodes[i], nodes[(i + 1) % m]);
  }
  s.set_magnet_volume(0.5 * area2 * g.thickness());
  s.set_mesh_quality(1.0);
  s.set_lower_die(0.0);
  s.set_upper_die(h0 / q);
  return s;
}

v1::InterfaceState KinematicBackend::advance(const v1::FemAdvance& a, wire::Progress& progress) {
  if (a.has_prescribed_pressure())
    throw std::invalid_argument(
        "the kinematic backend prescribes the cavity's motion and cannot take a prescribed "
        "pressure (two-way coupling needs a backend with a material model)");
  const auto n = setup_.stroke().increments();
  if (a.increment() > n)
    throw std::invalid_argument("increment " + std::to_string(a.increment()) +
                                " is past the last one (" + std::to_string(n) + ")");
  progress.set("kinematic", 1.0);
  increment_ = a.increment();
  return state_at(increment_, setup_.stroke().final_reduction() * increment_ / n);
}

std::unique_ptr<FemBackend::State> KinematicBackend::save() const {
  auto s = std::make_unique<Saved>();
  s->increment = increment_;
  return s;
}

void KinematicBackend::restore(const State& state) {
  increment_ = dynamic_cast<const Saved&>(state).increment;
}

}  // namespace mushy::fem
