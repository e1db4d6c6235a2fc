#include "fem_service/backends/kinematic/kinematic_backend.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

namespace mushy::fem {

struct KinematicBackend::Saved : State {
  std::uint32_t increment = 0;
  double volume_ratio = 1.0;
};

namespace {

// The volume the part x >= 0 of a closed polygon (x = r, y = z) sweeps about the axis: the
// polygon clipped to the half-plane, then Pappus, V = 2π ∫∫ r dA, exact for straight edges.
double revolved_volume(const std::vector<Vec2>& poly) {
  std::vector<Vec2> half;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n];
    if (a.x >= 0.0) half.push_back(a);
    if ((a.x >= 0.0) != (b.x >= 0.0)) half.push_back({0.0, a.y + (b.y - a.y) * a.x / (a.x - b.x)});
  }
  double m = 0.0;  // 6 ∫∫ r dA
  for (std::size_t i = 0; i < half.size(); ++i) {
    const Vec2 a = half[i], b = half[(i + 1) % half.size()];
    m += (a.x + b.x) * cross(a, b);
  }
  return 2.0 * std::numbers::pi * m / 6.0;
}

// The undeformed cavity's meridian profile: the nodes x >= 0 of the whole section `poly`, from
// where it enters x >= 0 at the bottom to where it leaves it at the top, with the axis points
// added where no node lies on the axis (odd fem.nodes_per_side).
std::vector<Vec2> meridian_half(const std::vector<Vec2>& poly) {
  const std::size_t n = poly.size();
  std::size_t start = 0;
  while (!(poly[start].x < 0.0 && poly[(start + 1) % n].x >= 0.0)) ++start;
  std::vector<Vec2> half;
  for (std::size_t k = 1; k <= n; ++k) {
    const Vec2 a = poly[(start + k - 1) % n], b = poly[(start + k) % n];
    if (a.x < 0.0 && b.x > 0.0) half.push_back({0.0, a.y});  // the bottom's axis point
    if (b.x >= 0.0) half.push_back(b);
    if (a.x > 0.0 && b.x < 0.0) half.push_back({0.0, a.y});  // the top's
    if (a.x >= 0.0 && b.x < 0.0) break;
  }
  return half;
}

// The mean of per-segment pressures weighted by the segments' lengths (axisymmetric: by the
// areas of the frusta the meridian profile's segments sweep, length × mean radius).
double mean_segment_pressure(const v1::InterfaceState& s, const v1::FemAdvance& a) {
  const int nodes = s.coords_size() / 2;
  const int m = s.meridian() ? nodes - 1 : nodes;
  if (a.segment_pressure_size() != m)
    throw std::invalid_argument("fem_advance.segment_pressure has " +
                                std::to_string(a.segment_pressure_size()) +
                                " values but the interface has " + std::to_string(m) +
                                " segments: one per segment is needed");
  double pl = 0.0, l = 0.0;
  for (int i = 0; i < m; ++i) {
    const int j = (i + 1) % nodes;
    const double len =
        std::hypot(s.coords(2 * j) - s.coords(2 * i), s.coords(2 * j + 1) - s.coords(2 * i + 1)) *
        (s.meridian() ? 0.5 * (s.coords(2 * i) + s.coords(2 * j)) : 1.0);
    pl += a.segment_pressure(i) * len;
    l += len;
  }
  return pl / l;
}

}  // namespace

ParamList KinematicBackend::parameters() const {
  const auto& g = setup_.geometry();
  const auto& k = setup_.kinematic();
  const auto& st = setup_.stroke();
  const bool axi = g.dimension() == v1::DIMENSION_AXISYMMETRIC;
  ParamList out = {
      {"fem.backend", name()},
      {"geometry.dimension", axi ? "axisymmetric" : "plane-strain"},
      {"geometry.magnet_width", param_text(g.magnet_width())},
      {"geometry.magnet_height", param_text(g.magnet_height())},
      {"stroke.final_reduction", param_text(st.final_reduction())},
      {"stroke.die_speed", param_text(st.die_speed())},
      {"stroke.increments", param_text(st.increments())},
      {"fem.barrelling", param_text(k.barrelling())},
      {"fem.nodes_per_side", param_text(k.nodes_per_side())},
      {"fem.hold_pressure", param_text(k.hold_pressure())},
      {"fem.capsule_viscosity", param_text(k.capsule_viscosity())},
  };
  if (!axi) out.emplace_back("geometry.thickness", param_text(g.thickness()));
  return out;
}

v1::InterfaceState KinematicBackend::setup(const v1::FemSetup& s) {
  const auto& g = s.geometry();
  const auto& k = s.kinematic();
  const auto& st = s.stroke();
  if (g.dimension() != v1::DIMENSION_PLANE_STRAIN && g.dimension() != v1::DIMENSION_AXISYMMETRIC)
    throw std::invalid_argument(
        "geometry.dimension: the kinematic backend supports plane-strain and axisymmetric");
  const bool axi = g.dimension() == v1::DIMENSION_AXISYMMETRIC;
  if (!(g.magnet_width() > 0.0) || !(g.magnet_height() > 0.0) || !(axi || g.thickness() > 0.0))
    throw std::invalid_argument(
        "geometry.magnet_width, magnet_height and thickness must be positive");
  if (!(st.final_reduction() > 0.0 && st.final_reduction() <= 0.9))
    throw std::invalid_argument("stroke.final_reduction must be in (0 %, 90 %]");
  if (!(st.die_speed() > 0.0)) throw std::invalid_argument("stroke.die_speed must be positive");
  if (st.increments() < 1) throw std::invalid_argument("stroke.increments must be at least 1");
  if (!(k.barrelling() >= 0.0 && k.barrelling() <= 1.0))
    throw std::invalid_argument("fem.barrelling must be in [0, 1]");
  // The schema's range; above it the node count overflows int (2^31 gave an interface of 0 nodes).
  if (k.nodes_per_side() < 2 || k.nodes_per_side() > 10000)
    throw std::invalid_argument("fem.nodes_per_side = " + std::to_string(k.nodes_per_side()) +
                                ": must be in [2, 10000]");
  if (!(k.capsule_viscosity() >= 0.0) || !std::isfinite(k.hold_pressure()))
    throw std::invalid_argument(
        "fem.capsule_viscosity must be positive (0: no pressure response) and fem.hold_pressure "
        "finite");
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
  if (axi) reference_ = meridian_half(reference_);  // the interface is what the FEM models
  increment_ = 0;
  volume_ratio_ = 1.0;
  return state_at(0, 0.0);
}

v1::InterfaceState KinematicBackend::state_at(std::uint32_t increment, double r, double J) const {
  const auto& g = setup_.geometry();
  const double h0 = g.magnet_height();
  const double q = 1.0 / (1.0 - r);
  const double c = setup_.kinematic().barrelling() * (q - 1.0);
  // Constant volume: plane strain ∫ width dy = w0 λ h (1 + 2c/3); axisymmetric ∫ π r² dz =
  // π R0² λ² h (1 + 4c/3 + 8c²/15) (the means of (1 − s²) and (1 − s²)² over s are 2/3, 8/15).
  const bool axi = g.dimension() == v1::DIMENSION_AXISYMMETRIC;
  const double lambda =
      axi ? std::sqrt(q / (1.0 + 4.0 * c / 3.0 + 8.0 * c * c / 15.0)) : q / (1.0 + 2.0 * c / 3.0);
  // The volume ratio J stretches the radius by √J in axisymmetry.
  const double stretch = axi ? std::sqrt(J) : J;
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
    nodes.push_back({stretch * X.x * lambda * (1.0 + c * (1.0 - sy * sy)), X.y / q});
  }
  const auto m = static_cast<std::uint32_t>(nodes.size());
  s.set_meridian(axi);
  for (std::uint32_t i = 0; i < m; ++i) {
    s.add_coords(nodes[i].x);
    s.add_coords(nodes[i].y);
    if (!axi || i + 1 < m) {  // the meridian profile is open; the axis closes it
      s.add_segments(i);
      s.add_segments((i + 1) % m);
    }
    area2 += cross(nodes[i], nodes[(i + 1) % m]);
  }
  s.set_magnet_volume(axi ? revolved_volume(nodes) : 0.5 * area2 * g.thickness());
  s.set_mesh_quality(1.0);
  s.set_magnet_pressure(setup_.kinematic().hold_pressure());
  s.set_lower_die(0.0);
  s.set_upper_die(h0 / q);
  return s;
}

v1::InterfaceState KinematicBackend::advance(const v1::FemAdvance& a, wire::Progress& progress) {
  const auto n = setup_.stroke().increments();
  if (a.increment() > n)
    throw std::invalid_argument("increment " + std::to_string(a.increment()) +
                                " is past the last one (" + std::to_string(n) + ")");
  if (a.has_prescribed_pressure() && a.segment_pressure_size() > 0)
    throw std::invalid_argument(
        "fem_advance: prescribed_pressure and segment_pressure exclude each other");
  const auto& st = setup_.stroke();
  const double r = st.final_reduction() * a.increment() / n;
  double J = volume_ratio_;
  std::optional<double> pressure;
  if (a.has_prescribed_pressure() || a.segment_pressure_size() > 0) {
    const double p =
        a.has_prescribed_pressure()
            ? a.prescribed_pressure()
            : mean_segment_pressure(
                  state_at(increment_, st.final_reduction() * increment_ / n, volume_ratio_), a);
    if (!std::isfinite(p))
      throw std::invalid_argument("fem_advance: the prescribed cavity pressure is not finite");
    const double dt = st.final_reduction() * setup_.geometry().magnet_height() / st.die_speed() / n;
    const auto& k = setup_.kinematic();
    if (!(k.capsule_viscosity() > 0.0))
      throw std::invalid_argument(
          "a prescribed pressure needs fem.capsule_viscosity > 0 (the kinematic capsule's "
          "response to pressure)");
    J += dt * (p - k.hold_pressure()) / k.capsule_viscosity();
    // The viscous capsule is linear; far from J = 1 it is no model of a capsule any more.
    if (!(J > 0.5 && J < 2.0))
      throw std::runtime_error(
          "the cavity's volume ratio reached " + std::to_string(J) + " under a pressure of " +
          std::to_string(p * 1e-6) +
          " MPa (the kinematic capsule allows 0.5..2; the coupling is unstable or the pressure "
          "far from fem.hold_pressure)");
    pressure = p;
  }
  progress.set("kinematic", 1.0);
  increment_ = a.increment();
  volume_ratio_ = J;
  v1::InterfaceState s = state_at(increment_, r, J);
  if (pressure) s.set_magnet_pressure(*pressure);
  return s;
}

std::unique_ptr<FemBackend::State> KinematicBackend::save() const {
  auto s = std::make_unique<Saved>();
  s->increment = increment_;
  s->volume_ratio = volume_ratio_;
  return s;
}

void KinematicBackend::restore(const State& state) {
  const auto& s = dynamic_cast<const Saved&>(state);
  increment_ = s.increment;
  volume_ratio_ = s.volume_ratio;
}

}  // namespace mushy::fem
