#include "orchestrator/results/impl/section.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mushy::results::internal {
namespace {

double norm(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace

std::optional<Ellipse> spheroid_section_y0(const Vec3& centre, const Vec3& axis, double a,
                                           double b) {
  const double len = norm(axis);
  if (!(len > 0) || !std::isfinite(len)) {
    throw std::invalid_argument("spheroid_section_y0: the symmetry axis has length " +
                                std::to_string(len) + "; it must be a finite non-zero vector");
  }
  if (!(a > 0) || !(b > 0)) {
    throw std::invalid_argument("spheroid_section_y0: semi-axes " + std::to_string(a) + ", " +
                                std::to_string(b) + "; both must be positive");
  }
  const Vec3 n{axis[0] / len, axis[1] / len, axis[2] / len};
  // M = I/b² + k n nᵀ: the spheroid's quadric.
  const double k = 1 / (a * a) - 1 / (b * b), ib2 = 1 / (b * b);
  auto m = [&](int i, int j) { return (i == j ? ib2 : 0.0) + k * n[i] * n[j]; };
  // On the plane p − c = (X, qy, Z), qy = −c_y: wᵀ A w + 2 gᵀ w + c0 = 1 for w = (X, Z).
  const double qy = -centre[1];
  const double a00 = m(0, 0), a01 = m(0, 2), a11 = m(2, 2);
  const double g0 = qy * m(0, 1), g1 = qy * m(2, 1), c0 = qy * qy * m(1, 1);
  const double det = a00 * a11 - a01 * a01;  // > 0: a principal minor of a definite matrix
  // w0 = −A⁻¹ g, and (w − w0)ᵀ A (w − w0) = κ with κ = 1 − c0 + gᵀ A⁻¹ g.
  const double i00 = a11 / det, i01 = -a01 / det, i11 = a00 / det;
  const double w0 = -(i00 * g0 + i01 * g1), w1 = -(i01 * g0 + i11 * g1);
  const double kappa = 1 - c0 + g0 * (i00 * g0 + i01 * g1) + g1 * (i01 * g0 + i11 * g1);
  if (!(kappa > 0)) return std::nullopt;
  // Eigenvalues of A; θ is the direction of the larger one (the shorter semi-axis).
  const double mean = 0.5 * (a00 + a11);
  const double half = std::hypot(0.5 * (a00 - a11), a01);
  const double lmax = mean + half, lmin = mean - half;
  const double theta = 0.5 * std::atan2(2 * a01, a00 - a11);
  Ellipse e;
  e.cu = centre[0] + w0;
  e.cv = centre[2] + w1;
  e.a = std::sqrt(kappa / lmin);
  e.b = std::sqrt(kappa / lmax);
  e.angle = theta + 0.5 * std::numbers::pi;  // the longer axis, perpendicular to θ
  if (e.angle > 0.5 * std::numbers::pi) e.angle -= std::numbers::pi;
  return e;
}

std::vector<std::array<double, 2>> tetrahedron_section_y0(const std::array<Vec3, 4>& p) {
  std::vector<std::array<double, 2>> pts;
  double size = 0;
  for (const auto& v : p) size = std::max({size, std::abs(v[0]), std::abs(v[1]), std::abs(v[2])});
  const double tol = 1e-12 * std::max(size, 1e-300);
  auto add = [&pts, tol](double u, double v) {
    for (const auto& q : pts) {
      if (std::abs(q[0] - u) <= tol && std::abs(q[1] - v) <= tol) return;
    }
    pts.push_back({u, v});
  };
  for (const auto& v : p) {
    if (v[1] == 0) add(v[0], v[2]);
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      const double si = p[i][1], sj = p[j][1];
      if (!(si * sj < 0)) continue;
      const double t = si / (si - sj);
      add(p[i][0] + t * (p[j][0] - p[i][0]), p[i][2] + t * (p[j][2] - p[i][2]));
    }
  }
  if (pts.size() < 3) return {};
  double cu = 0, cv = 0;
  for (const auto& q : pts) {
    cu += q[0];
    cv += q[1];
  }
  cu /= static_cast<double>(pts.size());
  cv /= static_cast<double>(pts.size());
  std::sort(pts.begin(), pts.end(), [cu, cv](const auto& l, const auto& r) {
    return std::atan2(l[1] - cv, l[0] - cu) < std::atan2(r[1] - cv, r[0] - cu);
  });
  double area2 = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& s = pts[i];
    const auto& e = pts[(i + 1) % pts.size()];
    area2 += s[0] * e[1] - e[0] * s[1];
  }
  if (!(std::abs(area2) > tol * tol)) return {};  // collinear: no area
  return pts;
}

Vec3 axis_from_quaternion(const Quaternion& q) {
  const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  const double w = q[0] / len, x = q[1] / len, y = q[2] / len, z = q[3] / len;
  // The third column of the rotation matrix of q.
  return {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
}

Quaternion quaternion_from_axis(const Vec3& axis) {
  const double len = norm(axis);
  const Vec3 n{axis[0] / len, axis[1] / len, axis[2] / len};
  if (n[2] < -1 + 1e-12) return {0, 1, 0, 0};  // +z onto −z: half a turn about x
  // q ∝ (1 + ez·n, ez × n).
  Quaternion q{1 + n[2], -n[1], n[0], 0};
  const double ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  for (double& c : q) c /= ql;
  return q;
}

double sin_phi_3d(const Vec3& axis) {
  const double len = norm(axis);
  if (!(len > 0) || !std::isfinite(len)) return std::nan("");
  const double nz = axis[2] / len;
  return std::sqrt(std::max(0.0, 1 - nz * nz));
}

std::vector<double> whole_section(const std::vector<double>& coords) {
  const size_t m = coords.size() / 2;
  bool meridian = m >= 2 && coords.size() % 2 == 0 && coords[0] == 0.0 && coords[2 * m - 2] == 0.0;
  for (size_t i = 0; meridian && i < m; ++i) meridian = coords[2 * i] >= 0.0;
  if (!meridian) return coords;
  std::vector<double> out = coords;
  for (size_t i = m - 1; i-- > 1;) out.insert(out.end(), {-coords[2 * i], coords[2 * i + 1]});
  return out;
}

}  // namespace mushy::results::internal
