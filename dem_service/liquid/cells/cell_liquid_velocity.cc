#include "dem_service/liquid/cells/cell_liquid_velocity.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "dem_service/liquid/cells/vec3.h"
#include "support/vec2.h"

namespace mushy::dem::liquid {
namespace {

template <class Vec>
double component(const Vec& v, int k) {
  if constexpr (requires { v.z; }) {
    return k == 0 ? v.x : (k == 1 ? v.y : v.z);
  } else {
    return k == 0 ? v.x : v.y;
  }
}

template <class Vec>
Vec from_components(const double* c) {
  if constexpr (requires(Vec v) { v.z; }) {
    return Vec{c[0], c[1], c[2]};
  } else {
    return Vec{c[0], c[1]};
  }
}

// Solves a x = b in place (b: M rows of K right-hand sides) by Gaussian elimination with partial
// pivoting; false when a pivot is below `tiny` (the matrix is scaled to order one).
template <int M, int K>
bool solve(double (&a)[M][M], double (&b)[M][K], double tiny) {
  for (int col = 0; col < M; ++col) {
    int pivot = col;
    for (int r = col + 1; r < M; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    if (!(std::abs(a[pivot][col]) > tiny)) return false;
    if (pivot != col) {
      for (int c = 0; c < M; ++c) std::swap(a[col][c], a[pivot][c]);
      for (int c = 0; c < K; ++c) std::swap(b[col][c], b[pivot][c]);
    }
    for (int r = col + 1; r < M; ++r) {
      const double f = a[r][col] / a[col][col];
      for (int c = col; c < M; ++c) a[r][c] -= f * a[col][c];
      for (int c = 0; c < K; ++c) b[r][c] -= f * b[col][c];
    }
  }
  for (int r = M - 1; r >= 0; --r)
    for (int c = 0; c < K; ++c) {
      double s = b[r][c];
      for (int j = r + 1; j < M; ++j) s -= a[r][j] * b[j][c];
      b[r][c] = s / a[r][r];
    }
  return true;
}

}  // namespace

template <class Vec, int N>
const std::vector<Vec>& CellLiquidVelocity<Vec, N>::compute(const CellMesh<Vec, N>& mesh,
                                                            std::span<const Vec> centres,
                                                            std::span<const Vec> velocities) {
  const std::size_t n = centres.size();
  sums_.resize(n);
  std::memset(sums_.data(), 0, n * sizeof(Sums));
  // Pass 1: the weights and distances, for the scale of each grain's fit.
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (!is_active(mesh.status[c])) continue;
    const double w = mesh.shape[c].size;
    for (int g : mesh.vertices[c])
      for (int j : mesh.vertices[c]) {
        if (j == g) continue;
        const Vec d = centres[j] - centres[g];
        sums_[g].weight += w;
        sums_[g].dist2 += w * dot(d, d);
      }
  }
  // Pass 2: the normal equations in coordinates scaled by each grain's mean distance h, so the
  // matrix is of order one and the pivot test is relative.
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (!is_active(mesh.status[c])) continue;
    const double w = mesh.shape[c].size;
    for (int g : mesh.vertices[c]) {
      Sums& s = sums_[g];
      const double h = std::sqrt(s.dist2 / s.weight);
      for (int j : mesh.vertices[c]) {
        if (j == g) continue;
        const Vec d = centres[j] - centres[g];
        double row[kM] = {1.0};
        for (int k = 0; k < kD; ++k) row[k + 1] = component(d, k) / h;
        for (int r = 0; r < kM; ++r) {
          for (int q = 0; q < kM; ++q) s.a[r][q] += w * row[r] * row[q];
          for (int k = 0; k < kD; ++k) s.b[r][k] += w * row[r] * component(velocities[j], k);
        }
      }
    }
  }
  u_.assign(n, Vec{});
  for (std::size_t g = 0; g < n; ++g) {
    Sums& s = sums_[g];
    if (!(s.weight > 0.0)) continue;  // outside the liquid: at rest
    double mean[kD];
    for (int k = 0; k < kD; ++k) mean[k] = s.b[0][k] / s.a[0][0];  // a[0][0] = Σ w
    // The diagonal is of order Σ w; a pivot below 1e-8 of it: the neighbours span too little.
    if (solve<kM, kD>(s.a, s.b, 1e-8 * s.weight))
      u_[g] = from_components<Vec>(s.b[0]);
    else
      u_[g] = from_components<Vec>(mean);
  }
  return u_;
}

template class CellLiquidVelocity<Vec2, 3>;
template class CellLiquidVelocity<Vec3, 4>;

}  // namespace mushy::dem::liquid
