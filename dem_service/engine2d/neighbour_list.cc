#include "dem_service/engine2d/neighbour_list.h"

#include <algorithm>
#include <string>
#include <unordered_map>
#include <utility>

namespace mushy::dem {
namespace {

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(i) << 32) | j;
}
std::uint64_t wall_key(const WallEntry& w) {
  return (static_cast<std::uint64_t>(w.grain) << 32) | (static_cast<std::uint64_t>(w.kind) << 30) |
         w.feature;
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = norm2(d);
  const double s = len2 > 0.0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + d * s));
}

}  // namespace

void NeighbourList::clear_history() {
  for (auto& e : pairs_) e = PairEntry{e.i, e.j};
  for (auto& w : walls_) w = WallEntry{w.grain, w.feature, w.kind};
}

bool NeighbourList::needs_rebuild(const Particles& p, double wall_displacement) const {
  if (x0_.size() != p.size()) return true;
  double d2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i];
    d2 = std::max(d2, dx * dx + dy * dy);
  }
  const double d = std::sqrt(d2);
  return 2.0 * d > skin_ || d + wall_displacement > skin_;
}

void NeighbourList::build(const Particles& p, const WallPolygon* wall, const DiePlanes& dies,
                          double skin) {
  skin_ = skin;
  ++builds_;
  build_pairs(p, skin);
  build_walls(p, wall, dies, skin);
  x0_ = p.x;
  y0_ = p.y;
}

// Grain pairs within reach, by a cell grid of the bounding box (cells of the largest reach).
void NeighbourList::build_pairs(const Particles& p, double skin) {
  const std::size_t n = p.size();

  // Keep the history of contacts that were touching.
  std::unordered_map<std::uint64_t, const PairEntry*> old_pairs;
  for (const auto& e : pairs_)
    if (e.touching) old_pairs.emplace(pair_key(e.i, e.j), &e);
  std::vector<PairEntry> pairs;
  pairs.reserve(pairs_.size() + 16);

  if (n > 0) {
    double amax = 0.0;
    double xlo = p.x[0], xhi = p.x[0], ylo = p.y[0], yhi = p.y[0];
    for (std::size_t i = 0; i < n; ++i) {
      amax = std::max(amax, p.a[i]);
      xlo = std::min(xlo, p.x[i]);
      xhi = std::max(xhi, p.x[i]);
      ylo = std::min(ylo, p.y[i]);
      yhi = std::max(yhi, p.y[i]);
    }
    const double cell = 2.0 * amax + skin;
    const auto nx = static_cast<std::int64_t>(std::floor((xhi - xlo) / cell)) + 1;
    const auto ny = static_cast<std::int64_t>(std::floor((yhi - ylo) / cell)) + 1;
    head_.assign(static_cast<std::size_t>(nx * ny), -1);
    next_.assign(n, -1);
    auto cell_of = [&](std::size_t i, std::int64_t& cx, std::int64_t& cy) {
      cx = std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>((p.x[i] - xlo) / cell));
      cy = std::min<std::int64_t>(ny - 1, static_cast<std::int64_t>((p.y[i] - ylo) / cell));
    };
    for (std::size_t i = 0; i < n; ++i) {
      std::int64_t cx, cy;
      cell_of(i, cx, cy);
      auto& h = head_[static_cast<std::size_t>(cy * nx + cx)];
      next_[i] = h;
      h = static_cast<std::int32_t>(i);
    }
    auto consider = [&](std::size_t i, std::size_t j) {
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
      const double reach = p.a[i] + p.a[j] + skin;
      if (dx * dx + dy * dy >= reach * reach) return;
      const auto lo = static_cast<std::uint32_t>(std::min(i, j));
      const auto hi = static_cast<std::uint32_t>(std::max(i, j));
      PairEntry e{lo, hi};
      if (auto it = old_pairs.find(pair_key(lo, hi)); it != old_pairs.end()) e = *it->second;
      pairs.push_back(e);
    };
    // Each pair once: own cell (j after i in the chain) and four of the eight neighbours.
    static constexpr int kHalf[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (std::int64_t cy = 0; cy < ny; ++cy)
      for (std::int64_t cx = 0; cx < nx; ++cx)
        for (std::int32_t i = head_[static_cast<std::size_t>(cy * nx + cx)]; i >= 0;
             i = next_[static_cast<std::size_t>(i)]) {
          for (std::int32_t j = next_[static_cast<std::size_t>(i)]; j >= 0;
               j = next_[static_cast<std::size_t>(j)])
            consider(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
          for (const auto& o : kHalf) {
            const std::int64_t qx = cx + o[0], qy = cy + o[1];
            if (qx < 0 || qx >= nx || qy < 0 || qy >= ny) continue;
            for (std::int32_t j = head_[static_cast<std::size_t>(qy * nx + qx)]; j >= 0;
                 j = next_[static_cast<std::size_t>(j)])
              consider(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
          }
        }
    std::sort(pairs.begin(), pairs.end(), [](const PairEntry& l, const PairEntry& r) {
      return l.i != r.i ? l.i < r.i : l.j < r.j;
    });
  }
  pairs_.swap(pairs);
}

// Grain-wall candidates: edges within reach, and corners pointing into the cavity.
void NeighbourList::build_walls(const Particles& p, const WallPolygon* wall, const DiePlanes& dies,
                                double skin) {
  const std::size_t n = p.size();
  std::unordered_map<std::uint64_t, const WallEntry*> old_walls;
  for (const auto& w : walls_)
    if (w.touching) old_walls.emplace(wall_key(w), &w);
  std::vector<WallEntry> walls;
  const std::size_t m = wall ? wall->size() : 0;
  std::vector<std::uint32_t> reflex;
  for (std::size_t v = 0; v < m; ++v)
    if (wall->reflex(v)) reflex.push_back(static_cast<std::uint32_t>(v));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 c{p.x[i], p.y[i]};
    const double reach = p.a[i] + skin;
    auto add = [&](std::uint32_t feature, WallKind kind) {
      WallEntry w{static_cast<std::uint32_t>(i), feature, kind};
      if (auto it = old_walls.find(wall_key(w)); it != old_walls.end()) w = *it->second;
      walls.push_back(w);
    };
    for (std::size_t e = 0; e < m; ++e)
      if (distance_to_segment(c, wall->edge_start(e), wall->edge_end(e)) < reach)
        add(static_cast<std::uint32_t>(e), WallKind::kEdge);
    for (const auto v : reflex)
      if (norm(wall->node(v) - c) < reach) add(v, WallKind::kVertex);
    for (std::size_t k = 0; k < dies.size(); ++k)
      if (dot(c - dies.point(k), dies.inward_normal(k)) < reach)
        add(static_cast<std::uint32_t>(k), WallKind::kPlane);
  }
  walls_.swap(walls);
}

void NeighbourList::write(StateWriter& w) const {
  w.put_u64(pairs_.size());
  for (const PairEntry& e : pairs_) {
    w.put_u64(e.i);
    w.put_u64(e.j);
    w.put_f64(e.gamma);
    w.put_f64(e.warm);
    w.put_bool(e.touching);
  }
  w.put_u64(walls_.size());
  for (const WallEntry& e : walls_) {
    w.put_u64(e.grain);
    w.put_u64(e.feature);
    w.put_u64(static_cast<std::uint64_t>(e.kind));
    w.put_f64(e.gamma);
    w.put_bool(e.touching);
  }
  w.put_doubles(x0_);
  w.put_doubles(y0_);
  w.put_f64(skin_);
  w.put_u64(builds_);
}

void NeighbourList::read(StateReader& r, std::size_t grains, std::size_t wall_nodes,
                         std::size_t dies) {
  auto index = [&](const char* what, std::size_t limit) {
    const std::uint64_t v = r.get_u64(what);
    if (v >= limit)
      r.fail(std::string(what) + " = " + std::to_string(v) + ": must be below " +
             std::to_string(limit));
    return static_cast<std::uint32_t>(v);
  };
  NeighbourList l;
  l.pairs_.resize(r.get_count("neighbours.pairs", 33));
  for (PairEntry& e : l.pairs_) {
    e.i = index("a pair's first grain", grains);
    e.j = index("a pair's second grain", grains);
    if (e.i >= e.j) r.fail("a pair's grains must be listed in increasing order");
    e.gamma = r.get_f64("a pair's gamma");
    e.warm = r.get_f64("a pair's warm start");
    e.touching = r.get_bool("a pair's touching flag");
  }
  l.walls_.resize(r.get_count("neighbours.walls", 33));
  for (WallEntry& e : l.walls_) {
    e.grain = index("a wall entry's grain", grains);
    const std::uint64_t feature = r.get_u64("a wall entry's feature");
    const std::uint64_t kind = r.get_u64("a wall entry's kind");
    if (kind > static_cast<std::uint64_t>(WallKind::kPlane))
      r.fail("a wall entry's kind = " + std::to_string(kind) +
             ": must be 0 (edge), 1 (vertex) "
             "or 2 (plane)");
    e.kind = static_cast<WallKind>(kind);
    const std::size_t limit = e.kind == WallKind::kPlane ? dies : wall_nodes;
    if (feature >= limit)
      r.fail("a wall entry's feature = " + std::to_string(feature) + ": must be below " +
             std::to_string(limit) + (e.kind == WallKind::kPlane ? " (dies)" : " (wall nodes)"));
    e.feature = static_cast<std::uint32_t>(feature);
    e.gamma = r.get_f64("a wall entry's gamma");
    e.touching = r.get_bool("a wall entry's touching flag");
  }
  l.x0_ = r.get_doubles("neighbours.x0");
  if (!l.x0_.empty() && l.x0_.size() != grains)
    r.fail("neighbours.x0 has " + std::to_string(l.x0_.size()) + " entries, expected none or " +
           std::to_string(grains));
  l.y0_ = r.get_doubles("neighbours.y0", l.x0_.size());
  l.skin_ = r.get_f64("neighbours.skin");
  l.builds_ = r.get_u64("neighbours.builds");
  *this = std::move(l);
}

}  // namespace mushy::dem
