#pragma once
// The magnet cavity's side of the capsule functional [2.7], as plain geometry on the wall's node
// positions (no deal.II): the cavity volume V_m and its derivatives (the volume multiplier's
// constraint G), the volume each wall edge sweeps over a step (segment pressures), and the
// bookkeeping between the DEM's interface segments and the modelled half's wall.
//
// The cavity wall is a chain of nodes, counter-clockwise, from the axis to the axis; "reported"
// nodes are those given to the DEM (not remeshing's midpoints).
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <vector>

#include "support/vec2.h"

namespace mushy::fem::capsule::internal {

// One edge p -> q of a closed chain's volume: c = int P(x) dy along the edge, its gradient and
// Hessian in (px, py, qx, qy).
struct EdgeTerm {
  double value = 0.0;
  std::array<double, 4> gradient{};
  std::array<std::array<double, 4>, 4> hessian{};
};
EdgeTerm edge_term(Vec2 p, Vec2 q, bool axisymmetric, double thickness);

// The cavity's volume as sum over the closed chain of int P(x) dy (Green), its gradient and the
// Hessian of each segment, for the chain's node positions p. Plane strain P = t x (area x t),
// axisymmetric P = pi x^2 (volume of revolution).
struct CavityVolume {
  double volume = 0.0;
  std::vector<std::array<double, 2>> gradient;                // per chain node
  std::vector<std::array<std::array<double, 4>, 4>> hessian;  // per segment (xi, yi, xj, yj)
};
CavityVolume cavity_volume(const std::vector<Vec2>& p, bool axisymmetric, double thickness);

// The volume that edge a -> b of the counter-clockwise cavity wall sweeps into the cavity when
// its ends move to a1, b1 (straight paths); gradient and Hessian in (a1x, a1y, b1x, b1y).
EdgeTerm swept_volume(Vec2 a, Vec2 b, Vec2 a1, Vec2 b1, bool axisymmetric, double thickness);

// What the cavity's wall carries: the volume constraint (no pressure), a prescribed uniform
// pressure, or that plus a deviation per reported interface segment of the modelled half (the
// chain's edges take their segment's value, so it survives remeshing's subdivision of the chain).
struct CavityLoad {
  std::optional<double> pressure;         // Pa, compression positive
  std::vector<double> segment_deviation;  // Pa per reported segment of the half, from `pressure`
  bool per_segment() const { return !segment_deviation.empty(); }
};

// The reported segment (of the modelled half) each chain edge e -> e + 1 belongs to.
std::vector<std::size_t> edge_segments(const std::vector<unsigned>& chain,
                                       const std::vector<char>& reported);

// The reported nodes' positions, in chain order (`points` are the chain's positions).
std::vector<Vec2> reported_points(const std::vector<Vec2>& points,
                                  const std::vector<unsigned>& chain,
                                  const std::vector<char>& reported);

// interface_polygon(): plane strain, the m reported nodes, then the m - 2 mirrored ones between
// the symmetry-plane nodes (2m - 2 segments, closed); axisymmetric, the meridian profile, the m
// reported nodes from the axis at the bottom to the axis at the top (m - 1 segments, open).
std::size_t interface_segment_count(std::size_t reported_nodes, bool axisymmetric);
std::vector<Vec2> mirrored_polygon(const std::vector<Vec2>& reported);

// The interface's n segment pressures -> the modelled half's, checked (std::invalid_argument)
// for their count and finiteness: plane strain, the whole width's mean of mirror images;
// axisymmetric, the meridian profile's, as they are.
std::vector<double> half_segment_pressures(const std::vector<double>& segment_pressure,
                                           std::size_t n, bool axisymmetric);
// Weighted by the reported segments' lengths (axisymmetric: the areas they sweep about the
// axis), written as p_0 + mean(p - p_0) so that equal pressures give exactly that pressure.
double mean_segment_pressure(const std::vector<Vec2>& reported, const std::vector<double>& half,
                             bool axisymmetric);

// |a - b|, summed in deal.II's Point::distance order (so results match it bit for bit).
inline double point_distance(Vec2 a, Vec2 b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace mushy::fem::capsule::internal
