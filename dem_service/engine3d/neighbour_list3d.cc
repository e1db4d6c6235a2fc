#include "dem_service/engine3d/neighbour_list3d.h"

#include <algorithm>
#include <string>

namespace mushy::dem3d {
namespace {

PairEntry3D pair_entry(std::size_t i, std::size_t j) {
  PairEntry3D e;
  e.i = static_cast<std::uint32_t>(i);
  e.j = static_cast<std::uint32_t>(j);
  return e;
}
WallEntry3D wall_entry(std::size_t grain, std::size_t feature, WallKind3D kind) {
  WallEntry3D w;
  w.grain = static_cast<std::uint32_t>(grain);
  w.feature = static_cast<std::uint32_t>(feature);
  w.kind = kind;
  return w;
}

std::uint64_t key(const PairEntry3D& e) {
  return (static_cast<std::uint64_t>(e.i) << 32) | e.j;
}
std::uint64_t key(const WallEntry3D& w) {
  return (static_cast<std::uint64_t>(w.grain) << 32) | (static_cast<std::uint64_t>(w.kind) << 30) |
         w.feature;
}

// Copy the history of touching old entries onto the new ones with the same key; both sorted.
template <class Entry>
void carry_history(const std::vector<Entry>& old_list, std::vector<Entry>& new_list) {
  auto o = old_list.begin();
  for (Entry& e : new_list) {
    const std::uint64_t k = key(e);
    while (o != old_list.end() && key(*o) < k) ++o;
    if (o != old_list.end() && key(*o) == k && o->touching) e = *o;
  }
}

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double s = std::clamp(dot(p - a, d) / norm2(d), 0.0, 1.0);
  return norm(p - (a + d * s));
}

}  // namespace

void NeighbourList3D::clear_history() {
  for (auto& e : pairs_) e = pair_entry(e.i, e.j);
  for (auto& w : walls_) w = wall_entry(w.grain, w.feature, w.kind);
}

bool NeighbourList3D::needs_rebuild(const Particles3D& p, double wall_displacement) const {
  if (x0_.size() != p.size()) return true;
  double d2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.x[i] - x0_[i], dy = p.y[i] - y0_[i], dz = p.z[i] - z0_[i];
    d2 = std::max(d2, dx * dx + dy * dy + dz * dz);
  }
  const double d = std::sqrt(d2);
  return 2.0 * d > skin_ || d + wall_displacement > skin_;
}

std::size_t NeighbourList3D::memory_bytes() const {
  return (pairs_.capacity() + scratch_pairs_.capacity()) * sizeof(PairEntry3D) +
         (walls_.capacity() + scratch_walls_.capacity()) * sizeof(WallEntry3D) +
         (x0_.capacity() + y0_.capacity() + z0_.capacity()) * sizeof(double) +
         (head_.capacity() + next_.capacity()) * sizeof(std::int32_t);
}

void NeighbourList3D::build(const Particles3D& p, const RevolvedProfile* profile,
                            const DiePlanes3D& dies, double skin) {
  skin_ = skin;
  ++builds_;
  build_pairs(p, skin);
  build_walls(p, profile, dies, skin);
  x0_ = p.x;
  y0_ = p.y;
  z0_ = p.z;
}

// Grain pairs within reach, by a cell grid of the bounding box.
void NeighbourList3D::build_pairs(const Particles3D& p, double skin) {
  const std::size_t n = p.size();
  std::vector<PairEntry3D>& pairs = scratch_pairs_;
  pairs.clear();

  if (n > 0) {
    double rmax = 0.0;
    Vec3 lo = p.position(0), hi = lo;
    for (std::size_t i = 0; i < n; ++i) {
      rmax = std::max(rmax, p.bounding_radius(i));
      lo = {std::min(lo.x, p.x[i]), std::min(lo.y, p.y[i]), std::min(lo.z, p.z[i])};
      hi = {std::max(hi.x, p.x[i]), std::max(hi.y, p.y[i]), std::max(hi.z, p.z[i])};
    }
    // Cells at least one interaction range wide; coarser when the grains are so spread out
    // that the grid would hold far more cells than grains (memory stays linear in n).
    double cell = 2.0 * rmax + skin;
    std::int64_t nx, ny, nz;
    for (;;) {
      nx = static_cast<std::int64_t>(std::floor((hi.x - lo.x) / cell)) + 1;
      ny = static_cast<std::int64_t>(std::floor((hi.y - lo.y) / cell)) + 1;
      nz = static_cast<std::int64_t>(std::floor((hi.z - lo.z) / cell)) + 1;
      if (static_cast<double>(nx) * ny * nz <= 4.0 * static_cast<double>(n) + 64.0) break;
      cell *= 1.5;
    }
    head_.assign(static_cast<std::size_t>(nx * ny * nz), -1);
    next_.assign(n, -1);
    auto index = [&](double v, double l, std::int64_t m) {
      return std::min<std::int64_t>(m - 1, static_cast<std::int64_t>((v - l) / cell));
    };
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t c =
          (index(p.z[i], lo.z, nz) * ny + index(p.y[i], lo.y, ny)) * nx + index(p.x[i], lo.x, nx);
      next_[i] = head_[static_cast<std::size_t>(c)];
      head_[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(i);
    }
    // Pairs generated grain by grain in index order, each grain with the later grains of the 27
    // cells around it: the list comes out in key order after sorting each grain's few partners
    // (no sort of the whole list), and the scan walks the grain arrays in the order the force
    // loop reads them. A chain holds its cell's grains in decreasing index (pushed in
    // increasing order), so it stops at the first grain before i.
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t cx = index(p.x[i], lo.x, nx), cy = index(p.y[i], lo.y, ny),
                         cz = index(p.z[i], lo.z, nz);
      const std::size_t first = pairs.size();
      for (std::int64_t qz = std::max<std::int64_t>(cz - 1, 0); qz <= std::min(cz + 1, nz - 1);
           ++qz)
        for (std::int64_t qy = std::max<std::int64_t>(cy - 1, 0); qy <= std::min(cy + 1, ny - 1);
             ++qy)
          for (std::int64_t qx = std::max<std::int64_t>(cx - 1, 0); qx <= std::min(cx + 1, nx - 1);
               ++qx)
            for (std::int32_t j = head_[static_cast<std::size_t>((qz * ny + qy) * nx + qx)];
                 j > static_cast<std::int32_t>(i); j = next_[static_cast<std::size_t>(j)]) {
              const auto sj = static_cast<std::size_t>(j);
              const double dx = p.x[sj] - p.x[i], dy = p.y[sj] - p.y[i], dz = p.z[sj] - p.z[i];
              const double reach = p.bounding_radius(i) + p.bounding_radius(sj) + skin;
              if (dx * dx + dy * dy + dz * dz < reach * reach) pairs.push_back(pair_entry(i, sj));
            }
      std::sort(pairs.begin() + static_cast<std::ptrdiff_t>(first), pairs.end(),
                [](const PairEntry3D& l, const PairEntry3D& r) { return l.j < r.j; });
    }
  }
  carry_history(pairs_, pairs);
  pairs_.swap(pairs);
}

// Grain-wall candidates, generated in key order (grain, kind, feature).
void NeighbourList3D::build_walls(const Particles3D& p, const RevolvedProfile* profile,
                                  const DiePlanes3D& dies, double skin) {
  const std::size_t n = p.size();
  std::vector<WallEntry3D>& walls = scratch_walls_;
  walls.clear();
  const std::size_t segments = profile ? profile->segments() : 0;
  std::vector<std::uint32_t> reflex;
  for (std::size_t k = 0; profile && k < profile->nodes(); ++k)
    if (profile->reflex(k)) reflex.push_back(static_cast<std::uint32_t>(k));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 c = p.position(i);
    const double reach = p.bounding_radius(i) + skin;
    for (std::size_t k = 0; k < dies.size(); ++k)
      if (dot(c - dies.point(k), dies.inward_normal(k)) < reach)
        walls.push_back(wall_entry(i, k, WallKind3D::kPlane));
    if (segments == 0) continue;
    const Vec2 rz = meridian(c).rz;
    for (std::size_t s = 0; s < segments; ++s)
      if (distance_to_segment(rz, profile->node(s), profile->node(s + 1)) < reach)
        walls.push_back(wall_entry(i, s, WallKind3D::kSegment));
    for (const auto k : reflex)
      if (norm(profile->node(k) - rz) < reach) walls.push_back(wall_entry(i, k, WallKind3D::kRing));
  }
  carry_history(walls_, walls);
  walls_.swap(walls);
}

namespace {
void put_vec3(dem::StateWriter& w, Vec3 v) {
  w.put_f64(v.x);
  w.put_f64(v.y);
  w.put_f64(v.z);
}
Vec3 get_vec3(dem::StateReader& r, const char* what) {
  Vec3 v;
  v.x = r.get_f64(what);
  v.y = r.get_f64(what);
  v.z = r.get_f64(what);
  return v;
}
}  // namespace

void NeighbourList3D::write(dem::StateWriter& w) const {
  w.put_u64(pairs_.size());
  for (const PairEntry3D& e : pairs_) {
    w.put_u64(e.i);
    w.put_u64(e.j);
    put_vec3(w, e.gamma);
    w.put_f64(e.warm);  // raw bytes: a NaN (cold start) stays a NaN
    w.put_bool(e.touching);
  }
  w.put_u64(walls_.size());
  for (const WallEntry3D& e : walls_) {
    w.put_u64(e.grain);
    w.put_u64(e.feature);
    w.put_u64(static_cast<std::uint64_t>(e.kind));
    put_vec3(w, e.gamma);
    w.put_bool(e.touching);
  }
  w.put_doubles(x0_);
  w.put_doubles(y0_);
  w.put_doubles(z0_);
  w.put_f64(skin_);
  w.put_u64(builds_);
}

void NeighbourList3D::read(dem::StateReader& r, std::size_t grains, std::size_t dies,
                           std::size_t segments, std::size_t nodes) {
  auto index = [&](const char* what, std::size_t limit, const char* of) {
    const std::uint64_t v = r.get_u64(what);
    if (v >= limit)
      r.fail(std::string(what) + " = " + std::to_string(v) + ": must be below " +
             std::to_string(limit) + " (" + of + ")");
    return static_cast<std::uint32_t>(v);
  };
  NeighbourList3D l;
  // Entry sizes: pair 2 u64 + 4 f64 + bool = 49 bytes, wall 3 u64 + 3 f64 + bool = 49.
  l.pairs_.resize(r.get_count("neighbours.pairs", 49));
  for (std::size_t k = 0; k < l.pairs_.size(); ++k) {
    PairEntry3D& e = l.pairs_[k];
    e.i = index("a pair's first grain", grains, "grains");
    e.j = index("a pair's second grain", grains, "grains");
    if (e.i >= e.j) r.fail("a pair's grains must be listed in increasing order");
    if (k > 0 && key(e) <= key(l.pairs_[k - 1]))
      r.fail("the pairs must be sorted by (i, j) without repeats (pair " + std::to_string(k) + ")");
    e.gamma = get_vec3(r, "a pair's gamma");
    e.warm = r.get_f64("a pair's warm start");
    e.touching = r.get_bool("a pair's touching flag");
  }
  l.walls_.resize(r.get_count("neighbours.walls", 49));
  for (std::size_t k = 0; k < l.walls_.size(); ++k) {
    WallEntry3D& e = l.walls_[k];
    e.grain = index("a wall entry's grain", grains, "grains");
    const std::uint64_t feature = r.get_u64("a wall entry's feature");
    const std::uint64_t kind = r.get_u64("a wall entry's kind");
    if (kind > static_cast<std::uint64_t>(WallKind3D::kRing))
      r.fail("a wall entry's kind = " + std::to_string(kind) +
             ": must be 0 (die plane), 1 (profile segment) or 2 (profile ring)");
    e.kind = static_cast<WallKind3D>(kind);
    const std::size_t limit = e.kind == WallKind3D::kPlane     ? dies
                              : e.kind == WallKind3D::kSegment ? segments
                                                               : nodes;
    if (feature >= limit)
      r.fail("a wall entry's feature = " + std::to_string(feature) + ": must be below " +
             std::to_string(limit) +
             (e.kind == WallKind3D::kPlane     ? " (dies)"
              : e.kind == WallKind3D::kSegment ? " (profile segments)"
                                               : " (profile nodes)"));
    // Ring edges are interior (reflex) nodes: the engine gives their force to both segments.
    // (A profile has at least 2 nodes, so nodes - 2 does not wrap.)
    if (e.kind == WallKind3D::kRing && (feature == 0 || feature + 1 >= nodes))
      r.fail("a ring-edge wall entry's feature = " + std::to_string(feature) +
             ": must be an interior profile node (1 to " + std::to_string(nodes - 2) + ")");
    e.feature = static_cast<std::uint32_t>(feature);
    if (k > 0 && key(e) <= key(l.walls_[k - 1]))
      r.fail("the wall entries must be sorted by (grain, kind, feature) without repeats (entry " +
             std::to_string(k) + ")");
    e.gamma = get_vec3(r, "a wall entry's gamma");
    e.touching = r.get_bool("a wall entry's touching flag");
  }
  l.x0_ = r.get_doubles("neighbours.x0");
  if (!l.x0_.empty() && l.x0_.size() != grains)
    r.fail("neighbours.x0 has " + std::to_string(l.x0_.size()) + " entries, expected none or " +
           std::to_string(grains));
  l.y0_ = r.get_doubles("neighbours.y0", l.x0_.size());
  l.z0_ = r.get_doubles("neighbours.z0", l.x0_.size());
  l.skin_ = r.get_f64("neighbours.skin");
  if (!(l.skin_ >= 0.0)) r.fail("neighbours.skin must be >= 0");
  l.builds_ = r.get_u64("neighbours.builds");
  *this = std::move(l);
}

}  // namespace mushy::dem3d
