// The structured initial mesh; see initial_mesh.h.
#include "fem_service/backends/dealii/initial_mesh.h"

#include <algorithm>
#include <cmath>

namespace mushy::fem::capsule::internal {

InitialMesh make_initial_mesh(const Geometry& g, double element_size) {
  const double w2 = g.width / 2, a = g.cavity_width / 2, h = g.height;
  const bool cavity = a > 0.0;
  const bool through = cavity && g.through_hole;
  const double y0 = through ? 0.0 : (h - g.cavity_height) / 2, y1 = h - y0;
  // `walls`: which spans between the breaks are the capsule's wall, which keeps at least
  // kMinWallElements across however thin it is (a thin wall of one element bends stiffly).
  const auto lines = [&](std::vector<double> breaks, std::vector<bool> walls) {
    std::vector<double> out{breaks.front()};
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double len = breaks[k + 1] - breaks[k];
      const int least = walls[k] ? kMinWallElements : 1;
      const int n = std::max(least, static_cast<int>(std::lround(len / element_size)));
      for (int i = 1; i < n; ++i) out.push_back(breaks[k] + len * i / n);
      out.push_back(breaks[k + 1]);  // exactly: the cavity's corners are found by value
    }
    return out;
  };
  const std::vector<double> xs = !cavity   ? lines({0.0, w2}, {false})
                                 : through ? lines({a, w2}, {true})
                                           : lines({0.0, a, w2}, {false, true});
  const std::vector<double> ys = !cavity   ? lines({0.0, h}, {false})
                                 : through ? lines({0.0, h}, {false})
                                           : lines({0.0, y0, y1, h}, {true, false, true});
  const auto nx = xs.size(), ny = ys.size();
  const auto inside = [&](double x, double y) {
    return cavity && !through && x < a && y > y0 && y < y1;
  };
  std::vector<int> id(nx * ny, -1);
  InitialMesh out;
  MeshTopology& mesh = out.mesh;
  std::vector<std::array<std::size_t, 4>> grid_cells;
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      if (inside((xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2)) continue;
      grid_cells.push_back({j * nx + i, j * nx + i + 1, (j + 1) * nx + i, (j + 1) * nx + i + 1});
    }
  for (const auto& c : grid_cells) {
    std::array<unsigned, 4> cell{};
    for (int k = 0; k < 4; ++k) {
      if (id[c[k]] < 0) {
        id[c[k]] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back({xs[c[k] % nx], ys[c[k] / nx]});
      }
      cell[k] = static_cast<unsigned>(id[c[k]]);
    }
    mesh.cells.push_back(cell);
  }
  const std::size_t nv = mesh.vertices.size();
  out.on_axis.assign(nv, 0);
  out.on_interface.assign(nv, 0);
  for (std::size_t k = 0; k < nv; ++k) out.on_axis[k] = mesh.vertices[k].x == 0.0;
  if (cavity && !through) {
    const auto find = [&](double v, const std::vector<double>& l) {
      return static_cast<std::size_t>(std::find(l.begin(), l.end(), v) - l.begin());
    };
    auto& chain = out.chain;
    const std::size_t ia = find(a, xs), j0 = find(y0, ys), j1 = find(y1, ys);
    for (std::size_t i = 0; i <= ia; ++i) chain.push_back(static_cast<unsigned>(id[j0 * nx + i]));
    for (std::size_t j = j0 + 1; j <= j1; ++j)
      chain.push_back(static_cast<unsigned>(id[j * nx + ia]));
    for (std::size_t i = ia; i-- > 0;) chain.push_back(static_cast<unsigned>(id[j1 * nx + i]));
    for (const unsigned c : chain) out.on_interface[c] = 1;
  }
  return out;
}

}  // namespace mushy::fem::capsule::internal
