#include "fem_service/backends/dealii/field_transfer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mushy::fem::capsule {
namespace {

std::array<double, 4> shape(double xi, double eta) {
  return {(1 - xi) * (1 - eta), xi * (1 - eta), (1 - xi) * eta, xi * eta};
}

// Inverse of the bilinear map by Newton; false if it does not converge.
bool to_unit(const QuadMesh& m, unsigned c, Vec2 p, double& xi, double& eta) {
  const auto& v = m.cells[c];
  const Vec2 x0 = m.vertices[v[0]], x1 = m.vertices[v[1]], x2 = m.vertices[v[2]],
             x3 = m.vertices[v[3]];
  xi = eta = 0.5;
  for (int it = 0; it < 30; ++it) {
    const Vec2 r = map_to_real(m, c, xi, eta) - p;
    const Vec2 dxi = (x1 - x0) * (1 - eta) + (x3 - x2) * eta;
    const Vec2 deta = (x2 - x0) * (1 - xi) + (x3 - x1) * xi;
    const double det = cross(dxi, deta);
    if (!(std::abs(det) > 0.0)) return false;
    const double dx = (r.x * deta.y - r.y * deta.x) / det;
    const double de = (dxi.x * r.y - dxi.y * r.x) / det;
    xi -= dx;
    eta -= de;
    if (std::abs(dx) + std::abs(de) < 1e-13) return std::isfinite(xi) && std::isfinite(eta);
  }
  return false;
}

}  // namespace

Vec2 map_to_real(const QuadMesh& m, unsigned c, double xi, double eta) {
  const auto n = shape(xi, eta);
  Vec2 x{0.0, 0.0};
  for (int k = 0; k < 4; ++k) x = x + m.vertices[m.cells[c][k]] * n[k];
  return x;
}

std::vector<double> gauss_to_nodes(const QuadMesh& m, const std::vector<double>& gauss,
                                   double floor) {
  // 1D: values at g0, g1 = 1/2 -+ 1/(2 sqrt 3) extrapolated linearly to 0 and 1.
  const double g0 = 0.5 - 0.5 / std::sqrt(3.0), g1 = 0.5 + 0.5 / std::sqrt(3.0);
  const auto at = [&](double f0, double f1, double s) {
    return f0 + (f1 - f0) * (s - g0) / (g1 - g0);
  };
  std::vector<double> sum(m.vertices.size(), 0.0), weight(m.vertices.size(), 0.0);
  for (unsigned c = 0; c < m.cells.size(); ++c) {
    const double* q = &gauss[4 * c];  // (g0,g0) (g1,g0) (g0,g1) (g1,g1)
    const Vec2 a = m.vertices[m.cells[c][0]], b = m.vertices[m.cells[c][1]],
               d = m.vertices[m.cells[c][2]], e = m.vertices[m.cells[c][3]];
    const double area = 0.5 * std::abs(cross(e - a, d - b));
    const std::array<std::array<double, 2>, 4> corner{{{0, 0}, {1, 0}, {0, 1}, {1, 1}}};
    for (int k = 0; k < 4; ++k) {
      const double lo = at(q[0], q[1], corner[k][0]), hi = at(q[2], q[3], corner[k][0]);
      sum[m.cells[c][k]] += area * at(lo, hi, corner[k][1]);
      weight[m.cells[c][k]] += area;
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i)
    sum[i] = weight[i] > 0.0 ? std::max(sum[i] / weight[i], floor) : floor;
  return sum;
}

PointLocator::PointLocator(const QuadMesh& mesh) : mesh_(mesh) {
  Vec2 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec2 hi{-lo.x, -lo.y};
  for (const Vec2 p : mesh.vertices) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  const int n = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(mesh.cells.size()))));
  nx_ = ny_ = n;
  lo_ = lo;
  cell_size_ = {std::max((hi.x - lo.x) / n, 1e-300), std::max((hi.y - lo.y) / n, 1e-300)};
  buckets_.assign(static_cast<std::size_t>(nx_ * ny_), {});
  for (unsigned c = 0; c < mesh.cells.size(); ++c) {
    Vec2 a = mesh.vertices[mesh.cells[c][0]], b = a;
    for (const unsigned v : mesh.cells[c]) {
      a = {std::min(a.x, mesh.vertices[v].x), std::min(a.y, mesh.vertices[v].y)};
      b = {std::max(b.x, mesh.vertices[v].x), std::max(b.y, mesh.vertices[v].y)};
    }
    const auto ix = [&](double x) {
      return std::clamp(static_cast<int>((x - lo_.x) / cell_size_.x), 0, nx_ - 1);
    };
    const auto iy = [&](double y) {
      return std::clamp(static_cast<int>((y - lo_.y) / cell_size_.y), 0, ny_ - 1);
    };
    for (int j = iy(a.y); j <= iy(b.y); ++j)
      for (int i = ix(a.x); i <= ix(b.x); ++i) buckets_[j * nx_ + i].push_back(c);
  }
}

PointLocator::Hit PointLocator::locate(Vec2 p) const {
  const int i = std::clamp(static_cast<int>((p.x - lo_.x) / cell_size_.x), 0, nx_ - 1);
  const int j = std::clamp(static_cast<int>((p.y - lo_.y) / cell_size_.y), 0, ny_ - 1);
  Hit best;
  double best_out = std::numeric_limits<double>::max();
  const auto consider = [&](unsigned c) {
    double xi, eta;
    if (!to_unit(mesh_, c, p, xi, eta)) return false;
    const double out = std::max({-xi, xi - 1.0, -eta, eta - 1.0, 0.0});
    if (out < best_out) {
      best_out = out;
      best = {c, std::clamp(xi, 0.0, 1.0), std::clamp(eta, 0.0, 1.0), out <= 1e-10};
    }
    return best.inside;
  };
  for (const unsigned c : buckets_[j * nx_ + i])
    if (consider(c)) return best;
  // Outside every cell of its bucket: search all (rare; round-off on the boundary).
  for (unsigned c = 0; c < mesh_.cells.size(); ++c)
    if (consider(c)) return best;
  return best;
}

std::vector<double> interpolate(const QuadMesh& mesh, const PointLocator& locator,
                                const std::vector<double>& nodal, const std::vector<Vec2>& points) {
  std::vector<double> out;
  out.reserve(points.size());
  for (const Vec2 p : points) {
    const auto hit = locator.locate(p);
    const auto n = shape(hit.xi, hit.eta);
    double v = 0.0;
    for (int k = 0; k < 4; ++k) v += n[k] * nodal[mesh.cells[hit.cell][k]];
    out.push_back(v);
  }
  return out;
}

}  // namespace mushy::fem::capsule
