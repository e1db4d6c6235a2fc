#include "dem_service/neighbours/neighbour_list2d.h"

#include <algorithm>
#include <string>

#include "dem_service/neighbours/verlet_list_impl.h"

namespace mushy::dem {

template class VerletList<2, double, WallKind>;

namespace {

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = norm2(d);
  const double s = len2 > 0.0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + d * s));
}

}  // namespace

void NeighbourList::build(const Particles& p, const WallPolygon* wall, const DiePlanes& dies,
                          double skin) {
  rebuild(
      {p.x, p.y}, [&p](std::size_t i) { return p.a[i]; }, skin,
      [&](std::vector<WallEntry>& walls) { find_walls(p, wall, dies, skin, walls); });
}

// Grain-wall candidates in key order (grain, kind, feature): edges within reach, corners
// pointing into the cavity, dies.
void NeighbourList::find_walls(const Particles& p, const WallPolygon* wall, const DiePlanes& dies,
                               double skin, std::vector<WallEntry>& walls) {
  const std::size_t m = wall ? wall->size() : 0;
  std::vector<std::uint32_t> reflex;
  for (std::size_t v = 0; v < m; ++v)
    if (wall->reflex(v)) reflex.push_back(static_cast<std::uint32_t>(v));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 c{p.x[i], p.y[i]};
    const double reach = p.a[i] + skin;
    for (std::size_t e = 0; e < m; ++e)
      if (distance_to_segment(c, wall->edge_start(e), wall->edge_end(e)) < reach)
        walls.push_back(wall_entry(i, e, WallKind::kEdge));
    for (const auto v : reflex)
      if (norm(wall->node(v) - c) < reach) walls.push_back(wall_entry(i, v, WallKind::kVertex));
    for (std::size_t k = 0; k < dies.size(); ++k)
      if (dot(c - dies.point(k), dies.inward_normal(k)) < reach)
        walls.push_back(wall_entry(i, k, WallKind::kPlane));
  }
}

void NeighbourList::read(StateReader& r, std::size_t grains, std::size_t wall_nodes,
                         std::size_t dies) {
  read_lists(r, grains, [&](StateReader& rr, std::uint64_t kind, std::uint64_t feature) {
    if (kind > static_cast<std::uint64_t>(WallKind::kPlane))
      rr.fail("a wall entry's kind = " + std::to_string(kind) +
              ": must be 0 (edge), 1 (vertex) or 2 (plane)");
    const auto k = static_cast<WallKind>(kind);
    const std::size_t limit = k == WallKind::kPlane ? dies : wall_nodes;
    if (feature >= limit)
      rr.fail("a wall entry's feature = " + std::to_string(feature) + ": must be below " +
              std::to_string(limit) + (k == WallKind::kPlane ? " (dies)" : " (wall nodes)"));
    return k;
  });
}

}  // namespace mushy::dem
