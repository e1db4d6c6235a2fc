#include "dem_service/liquid/cells/cell_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mushy::dem::liquid {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// std::hypot (behind norm(Vec2)) is several times slower than this and the care it takes over
// overflow is not needed at grain scale.
double length(Vec2 a) {
  return std::sqrt(norm2(a));
}
Vec2 unit(Vec2 a) {
  const double n = length(a);
  return n > 0.0 ? a / n : Vec2{};
}

double angle_between(Vec2 u, Vec2 v) {
  return std::atan2(std::abs(cross(u, v)), dot(u, v));
}
double angle_between(Vec3 u, Vec3 v) {
  return std::atan2(norm(cross(u, v)), dot(u, v));
}

}  // namespace

std::array<double, 3> triangle_angles(Vec2 a, Vec2 b, Vec2 c) {
  return {angle_between(b - a, c - a), angle_between(c - b, a - b), angle_between(a - c, b - c)};
}

double gap_width(Vec2 a, Vec2 b, double ra, double rb) {
  return std::max(0.0, length(b - a) - ra - rb);
}

Vec2 arc_pressure_force_2d(double pressure, Vec2 c, double r, Vec2 a, Vec2 b) {
  const Vec2 u = unit(a - c), w = unit(b - c);
  const double cos_kappa = std::clamp(dot(u, w), -1.0, 1.0);
  const Vec2 n_p = -unit(u + w);  // from the arc's midpoint towards the centre
  return n_p * (pressure * r * std::sqrt(2.0 * (1.0 - cos_kappa)));  // [5.7]
}

CellShape<Vec2, 3> triangle_cell(const std::array<Vec2, 3>& x, const std::array<double, 3>& r,
                                 double min_angle_deg, double max_angle_deg, double thickness) {
  CellShape<Vec2, 3> s;
  const auto angle = triangle_angles(x[0], x[1], x[2]);
  s.size = 0.5 * std::abs(cross(x[1] - x[0], x[2] - x[0]));
  double solid = 0.0;
  for (int j = 0; j < 3; ++j) solid += 0.5 * r[j] * r[j] * angle[j];
  s.liquid = std::max(0.0, s.size - solid);
  s.centroid = (x[0] + x[1] + x[2]) / 3.0;
  const double la = length(x[1] - x[2]), lb = length(x[2] - x[0]), lc = length(x[0] - x[1]);
  s.circumradius = s.size > 0.0 ? la * lb * lc / (4.0 * s.size) : HUGE_VAL;
  const double lo = *std::min_element(angle.begin(), angle.end());
  const double hi = *std::max_element(angle.begin(), angle.end());
  s.degenerate = !(s.size > 0.0) || lo < min_angle_deg * kDeg || hi > max_angle_deg * kDeg;
  for (int j = 0; j < 3; ++j) {
    const int a = (j + 1) % 3, b = (j + 2) % 3;
    s.open[j] = gap_width(x[a], x[b], r[a], r[b]);
    s.unit_force[j] = arc_pressure_force_2d(thickness, x[j], r[j], x[a], x[b]);
  }
  return s;
}

std::array<double, 4> tetrahedron_solid_angles(const std::array<Vec3, 4>& x) {
  std::array<double, 4> omega{};
  for (int j = 0; j < 4; ++j) {
    const Vec3 a = normalized(x[(j + 1) % 4] - x[j]);
    const Vec3 b = normalized(x[(j + 2) % 4] - x[j]);
    const Vec3 c = normalized(x[(j + 3) % 4] - x[j]);
    const double num = std::abs(dot(a, cross(b, c)));
    const double den = 1.0 + dot(a, b) + dot(b, c) + dot(c, a);
    omega[j] = 2.0 * std::atan2(num, den);
  }
  return omega;
}

namespace {

double tet_volume(const std::array<Vec3, 4>& x) {
  return std::abs(dot(x[1] - x[0], cross(x[2] - x[0], x[3] - x[0]))) / 6.0;
}
double facet_area(const std::array<Vec3, 4>& x, int j) {
  const Vec3 a = x[(j + 1) % 4], b = x[(j + 2) % 4], c = x[(j + 3) % 4];
  return 0.5 * norm(cross(b - a, c - a));
}

}  // namespace

std::array<double, 4> tetrahedron_height_ratios(const std::array<Vec3, 4>& x) {
  const double v = tet_volume(x);
  // Regular tetrahedron of volume v: edge a = (6√2 v)^(1/3), height a √(2/3).
  const double h_reg = std::cbrt(6.0 * std::sqrt(2.0) * v) * std::sqrt(2.0 / 3.0);
  std::array<double, 4> ratio{};
  for (int j = 0; j < 4; ++j) {
    const double area = facet_area(x, j);
    ratio[j] = (area > 0.0 && h_reg > 0.0) ? (3.0 * v / area) / h_reg : 0.0;
  }
  return ratio;
}

std::array<double, 6> tetrahedron_dihedral_angles(const std::array<Vec3, 4>& x) {
  // Outward normal of facet k (opposite vertex k).
  std::array<Vec3, 4> n{};
  for (int k = 0; k < 4; ++k) {
    const Vec3 a = x[(k + 1) % 4], b = x[(k + 2) % 4], c = x[(k + 3) % 4];
    Vec3 m = cross(b - a, c - a);
    if (dot(m, x[k] - a) > 0.0) m = -m;
    n[k] = m;
  }
  constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> angle{};
  for (int e = 0; e < 6; ++e) {
    int other[2], m = 0;  // the two facets meeting at edge e are those opposite the others
    for (int k = 0; k < 4; ++k)
      if (k != kEdge[e][0] && k != kEdge[e][1]) other[m++] = k;
    angle[e] = std::numbers::pi - angle_between(n[other[0]], n[other[1]]);
  }
  return angle;
}

double open_face_area(Vec3 a, Vec3 b, Vec3 c, double ra, double rb, double rc) {
  const double area = 0.5 * norm(cross(b - a, c - a));
  const double sectors =
      0.5 * (ra * ra * angle_between(b - a, c - a) + rb * rb * angle_between(c - b, a - b) +
             rc * rc * angle_between(a - c, b - c));
  return std::max(0.0, area - sectors);
}

Vec3 cone_pressure_force_3d(double pressure, Vec3 c, double r, Vec3 a, Vec3 b, Vec3 d) {
  const std::array<Vec3, 3> u{normalized(a - c), normalized(b - c), normalized(d - c)};
  Vec3 sum{};
  for (int k = 0; k < 3; ++k) {
    const Vec3 p = u[(k + 1) % 3], q = u[(k + 2) % 3], other = u[k];
    Vec3 n = normalized(cross(p, q));
    if (dot(n, other) > 0.0) n = -n;  // out of the cone
    sum += n * (0.5 * r * r * angle_between(p, q));
  }
  return sum * pressure;  // [6.7]
}

CellShape<Vec3, 4> tetrahedron_cell(const std::array<Vec3, 4>& x, const std::array<double, 4>& r,
                                    double height_ratio_min, double height_ratio_max) {
  CellShape<Vec3, 4> s;
  s.size = tet_volume(x);
  const auto omega = tetrahedron_solid_angles(x);
  double solid = 0.0;
  for (int j = 0; j < 4; ++j) solid += omega[j] * r[j] * r[j] * r[j] / 3.0;
  s.liquid = std::max(0.0, s.size - solid);
  s.centroid = (x[0] + x[1] + x[2] + x[3]) / 4.0;
  // Circumcentre relative to x[0]: (|a|² b×c + |b|² c×a + |c|² a×b) / (2 a·(b×c)).
  const Vec3 a = x[1] - x[0], b = x[2] - x[0], c = x[3] - x[0];
  const double det = 2.0 * dot(a, cross(b, c));
  s.circumradius =
      det != 0.0
          ? norm((cross(b, c) * norm2(a) + cross(c, a) * norm2(b) + cross(a, b) * norm2(c)) / det)
          : HUGE_VAL;
  const auto ratio = tetrahedron_height_ratios(x);
  const double lo = *std::min_element(ratio.begin(), ratio.end());
  const double hi = *std::max_element(ratio.begin(), ratio.end());
  s.degenerate = !(s.size > 0.0) || lo < height_ratio_min || hi > height_ratio_max;
  for (int j = 0; j < 4; ++j) {
    const int i0 = (j + 1) % 4, i1 = (j + 2) % 4, i2 = (j + 3) % 4;
    s.open[j] = open_face_area(x[i0], x[i1], x[i2], r[i0], r[i1], r[i2]);
    s.unit_force[j] = cone_pressure_force_3d(1.0, x[j], r[j], x[i0], x[i1], x[i2]);
  }
  return s;
}

}  // namespace mushy::dem::liquid
