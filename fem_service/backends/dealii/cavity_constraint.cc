// The cavity's volume and its derivatives on plain node positions; see cavity_constraint.h.
#include "fem_service/backends/dealii/cavity_constraint.h"

#include <numbers>
#include <stdexcept>
#include <string>

namespace mushy::fem::capsule::internal {

EdgeTerm edge_term(Vec2 p, Vec2 q, bool axisymmetric, double thickness) {
  EdgeTerm e;
  const double xi = p.x, yi = p.y, xj = q.x, yj = q.y, dy = yj - yi;
  auto& h = e.hessian;
  if (axisymmetric) {
    const double k = std::numbers::pi / 3.0, s = xi * xi + xi * xj + xj * xj;
    e.value = k * dy * s;
    e.gradient = {k * dy * (2 * xi + xj), -k * s, k * dy * (xi + 2 * xj), k * s};
    h[0][0] = h[2][2] = 2 * k * dy;
    h[0][2] = h[2][0] = k * dy;
    h[0][1] = h[1][0] = -k * (2 * xi + xj);
    h[0][3] = h[3][0] = k * (2 * xi + xj);
    h[2][1] = h[1][2] = -k * (xi + 2 * xj);
    h[2][3] = h[3][2] = k * (xi + 2 * xj);
  } else {
    const double t = thickness;
    e.value = 0.5 * t * dy * (xi + xj);
    e.gradient = {0.5 * t * dy, -0.5 * t * (xi + xj), 0.5 * t * dy, 0.5 * t * (xi + xj)};
    h[0][1] = h[1][0] = h[2][1] = h[1][2] = -0.5 * t;
    h[0][3] = h[3][0] = h[2][3] = h[3][2] = 0.5 * t;
  }
  return e;
}

CavityVolume cavity_volume(const std::vector<Vec2>& p, bool axisymmetric, double thickness) {
  CavityVolume c;
  const std::size_t n = p.size();
  c.gradient.assign(n, {0.0, 0.0});
  c.hessian.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = s, j = (s + 1) % n;
    const EdgeTerm e = edge_term(p[i], p[j], axisymmetric, thickness);
    c.volume += e.value;
    c.gradient[i][0] += e.gradient[0];
    c.gradient[i][1] += e.gradient[1];
    c.gradient[j][0] += e.gradient[2];
    c.gradient[j][1] += e.gradient[3];
    c.hessian[s] = e.hessian;
  }
  return c;
}

// Minus Green's integral around the quadrilateral a b b1 a1: S = c(a1, b1) - c(a, b) + c(a, a1)
// - c(b, b1); exact for linear motion, since the swept region is bounded by those four straight
// edges.
EdgeTerm swept_volume(Vec2 a, Vec2 b, Vec2 a1, Vec2 b1, bool axisymmetric, double thickness) {
  EdgeTerm s = edge_term(a1, b1, axisymmetric, thickness);
  const EdgeTerm ta = edge_term(a, a1, axisymmetric, thickness);
  const EdgeTerm tb = edge_term(b, b1, axisymmetric, thickness);
  s.value += ta.value - tb.value - edge_term(a, b, axisymmetric, thickness).value;
  for (unsigned u = 0; u < 2; ++u) {
    s.gradient[u] += ta.gradient[2 + u];
    s.gradient[2 + u] -= tb.gradient[2 + u];
    for (unsigned w = 0; w < 2; ++w) {
      s.hessian[u][w] += ta.hessian[2 + u][2 + w];
      s.hessian[2 + u][2 + w] -= tb.hessian[2 + u][2 + w];
    }
  }
  return s;
}

std::vector<std::size_t> edge_segments(const std::vector<unsigned>& chain,
                                       const std::vector<char>& reported) {
  std::vector<std::size_t> segment;
  std::size_t s = 0;
  for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
    if (e > 0 && reported[chain[e]]) ++s;
    segment.push_back(s);
  }
  return segment;
}

std::vector<Vec2> reported_points(const std::vector<Vec2>& points,
                                  const std::vector<unsigned>& chain,
                                  const std::vector<char>& reported) {
  std::vector<Vec2> p;
  for (std::size_t k = 0; k < points.size(); ++k)
    if (reported[chain[k]]) p.push_back(points[k]);
  return p;
}

std::size_t interface_segment_count(std::size_t reported_nodes, bool axisymmetric) {
  if (reported_nodes < 2) return 0;
  return axisymmetric ? reported_nodes - 1 : 2 * reported_nodes - 2;
}

std::vector<Vec2> mirrored_polygon(const std::vector<Vec2>& reported) {
  std::vector<Vec2> out;
  if (reported.empty()) return out;
  for (const Vec2 q : reported) out.push_back(q);
  for (std::size_t k = reported.size() - 1; k-- > 1;)
    out.push_back({-reported[k].x, reported[k].y});
  return out;
}

// Plane strain: segment k of the modelled half (reported node k to k + 1) has its mirror image in
// segment n - 1 - k of the whole width's polygon; the symmetric model carries their mean (an
// antisymmetric part would need the whole width modelled). Axisymmetric: the meridian profile's
// segments are the half's.
std::vector<double> half_segment_pressures(const std::vector<double>& segment_pressure,
                                           std::size_t n, bool axisymmetric) {
  if (segment_pressure.size() != n)
    throw std::invalid_argument("segment_pressure has " + std::to_string(segment_pressure.size()) +
                                " values but the interface has " + std::to_string(n) +
                                " segments: give one pressure per InterfaceState segment");
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(segment_pressure[k]))
      throw std::invalid_argument("segment_pressure[" + std::to_string(k) +
                                  "] is not finite: pressures must be finite numbers (Pa)");
  if (axisymmetric) return segment_pressure;
  std::vector<double> half(n / 2);
  for (std::size_t k = 0; k < half.size(); ++k)
    half[k] = 0.5 * (segment_pressure[k] + segment_pressure[n - 1 - k]);
  return half;
}

double mean_segment_pressure(const std::vector<Vec2>& p, const std::vector<double>& half,
                             bool axisymmetric) {
  double sum = 0.0, weight = 0.0;
  for (std::size_t k = 0; k + 1 < p.size() && k < half.size(); ++k) {
    const double len = point_distance(p[k], p[k + 1]);
    const double w = axisymmetric ? std::numbers::pi * (p[k].x + p[k + 1].x) * len : len;
    sum += (half[k] - half[0]) * w;
    weight += w;
  }
  return weight > 0.0 ? half[0] + sum / weight : half[0];
}

}  // namespace mushy::fem::capsule::internal
