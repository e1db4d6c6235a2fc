#pragma once
// The grain sets and helpers of the 3D liquid-cell tests (cells_3d_test.cc,
// cells_3d_motion_test.cc).
#include <algorithm>
#include <array>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "dem_service/liquid/cells/cell_geometry.h"
#include "dem_service/liquid/cells/liquid_cells_3d.h"
#include "tests/liquid/quiet_liquid.h"  // quiet(): the cell tests' liquid

namespace mushy::dem::liquid::test3d {

inline constexpr double kPi = std::numbers::pi;

struct Grains {
  std::vector<Vec3> x, v;
  std::vector<double> r;
  void add(Vec3 p, double radius) {
    x.push_back(p);
    v.push_back({});
    r.push_back(radius);
  }
};

inline Grains cubic_lattice(int n, double d, double radius) {
  Grains g;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) g.add(Vec3(i, j, k) * d, radius);
  return g;
}

// Body-centred cubic block of m³ unit cubes: (m+1)³ corners and m³ centres. Its Delaunay
// tetrahedra are congruent disphenoids of volume d³/12 (the boundary's square pyramids split into
// two of them), so there are 12 m³.
inline Grains bcc_block(int m, double d, double radius) {
  Grains g;
  for (int k = 0; k <= m; ++k)
    for (int j = 0; j <= m; ++j)
      for (int i = 0; i <= m; ++i) g.add(Vec3(i, j, k) * d, radius);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) g.add(Vec3(i + 0.5, j + 0.5, k + 0.5) * d, radius);
  return g;
}
inline int bcc_centre(int m, int i, int j, int k) {
  return (m + 1) * (m + 1) * (m + 1) + (k * m + j) * m + i;
}

inline Grains jittered_lattice(int n, double d, double radius, double amplitude, unsigned seed) {
  Grains g = cubic_lattice(n, d, radius);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (auto& p : g.x) p += Vec3{u(rng), u(rng), u(rng)} * d;
  return g;
}

inline std::set<std::array<int, 4>> keys(const CellMesh<Vec3, 4>& m) {
  std::set<std::array<int, 4>> s;
  for (auto v : m.vertices) {
    std::sort(v.begin(), v.end());
    s.insert(v);
  }
  return s;
}

inline double det3(Vec3 a, Vec3 b, Vec3 c) {
  return dot(a, cross(b, c));
}

}  // namespace mushy::dem::liquid::test3d
