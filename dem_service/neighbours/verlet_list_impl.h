#pragma once
// The definitions of verlet_list.h, included only by the two lists that instantiate it
// (neighbour_list2d.cc, neighbour_list3d.cc).
#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>

#include "dem_service/neighbours/verlet_list.h"
#include "support/vec3.h"

namespace mushy::dem {
namespace verlet_detail {

template <class Gamma>
std::uint64_t key(const PairEntryOf<Gamma>& e) {
  return (static_cast<std::uint64_t>(e.i) << 32) | e.j;
}
template <class Kind, class Gamma>
std::uint64_t key(const WallEntryOf<Kind, Gamma>& w) {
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

// The squared distance of two grains' centres, summed axis by axis in order (x, y, z).
template <std::size_t D>
double distance2(const std::array<std::span<const double>, D>& x, std::size_t i, std::size_t j) {
  const double dx = x[0][j] - x[0][i];
  double s = dx * dx;
  for (std::size_t a = 1; a < D; ++a) {
    const double d = x[a][j] - x[a][i];
    s += d * d;
  }
  return s;
}

// The tangential spring in a checkpoint: its components as f64 (raw bytes).
inline void put_gamma(StateWriter& w, double g) {
  w.put_f64(g);
}
inline void put_gamma(StateWriter& w, const Vec3& g) {
  w.put_f64(g.x);
  w.put_f64(g.y);
  w.put_f64(g.z);
}
template <class Gamma>
Gamma get_gamma(StateReader& r, const char* what) {
  if constexpr (std::is_same_v<Gamma, double>) {
    return r.get_f64(what);
  } else {
    Gamma g;
    g.x = r.get_f64(what);
    g.y = r.get_f64(what);
    g.z = r.get_f64(what);
    return g;
  }
}
template <class Gamma>
inline constexpr std::size_t kGammaBytes = std::is_same_v<Gamma, double> ? 8 : 24;

inline std::uint32_t read_index(StateReader& r, const char* what, std::size_t limit,
                                const char* of) {
  const std::uint64_t v = r.get_u64(what);
  if (v >= limit)
    r.fail(std::string(what) + " = " + std::to_string(v) + ": must be below " +
           std::to_string(limit) + " (" + of + ")");
  return static_cast<std::uint32_t>(v);
}

}  // namespace verlet_detail

template <int D, class Gamma, class Kind>
auto VerletList<D, Gamma, Kind>::pair_entry(std::size_t i, std::size_t j) -> Pair {
  Pair e;
  e.i = static_cast<std::uint32_t>(i);
  e.j = static_cast<std::uint32_t>(j);
  return e;
}

template <int D, class Gamma, class Kind>
auto VerletList<D, Gamma, Kind>::wall_entry(std::size_t grain, std::size_t feature, Kind kind)
    -> Wall {
  Wall w;
  w.grain = static_cast<std::uint32_t>(grain);
  w.feature = static_cast<std::uint32_t>(feature);
  w.kind = kind;
  return w;
}

template <int D, class Gamma, class Kind>
void VerletList<D, Gamma, Kind>::clear_history() {
  for (auto& e : pairs_) e = pair_entry(e.i, e.j);
  for (auto& w : walls_) w = wall_entry(w.grain, w.feature, w.kind);
}

template <int D, class Gamma, class Kind>
void VerletList<D, Gamma, Kind>::invalidate() {
  for (auto& v : x0_) v.clear();
}

template <int D, class Gamma, class Kind>
bool VerletList<D, Gamma, Kind>::moved_past_skin(const Coords& x, double wall_displacement) const {
  const std::size_t n = x[0].size();
  if (x0_[0].size() != n) return true;
  double d2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[0][i] - x0_[0][i];
    double s = dx * dx;
    for (int a = 1; a < D; ++a) {
      const double d = x[a][i] - x0_[a][i];
      s += d * d;
    }
    d2 = std::max(d2, s);
  }
  const double d = std::sqrt(d2);
  return 2.0 * d > skin_ || d + wall_displacement > skin_;
}

template <int D, class Gamma, class Kind>
std::size_t VerletList<D, Gamma, Kind>::memory_bytes() const {
  std::size_t reference = 0;
  for (const auto& v : x0_) reference += v.capacity();
  return (pairs_.capacity() + scratch_pairs_.capacity()) * sizeof(Pair) +
         (walls_.capacity() + scratch_walls_.capacity()) * sizeof(Wall) +
         reference * sizeof(double) + (head_.capacity() + next_.capacity()) * sizeof(std::int32_t);
}

template <int D, class Gamma, class Kind>
template <class Radius, class FindWalls>
void VerletList<D, Gamma, Kind>::rebuild(const Coords& x, Radius radius, double skin,
                                         FindWalls find_walls) {
  skin_ = skin;
  ++builds_;
  find_pairs(x, radius, skin);
  scratch_walls_.clear();
  find_walls(scratch_walls_);
  verlet_detail::carry_history(walls_, scratch_walls_);
  walls_.swap(scratch_walls_);
  for (int a = 0; a < D; ++a) x0_[a].assign(x[a].begin(), x[a].end());
}

template <int D, class Gamma, class Kind>
std::int64_t VerletList<D, Gamma, Kind>::cell_of(const Coords& x, std::size_t i, int axis) const {
  return std::min<std::int64_t>(cells_[axis] - 1,
                                static_cast<std::int64_t>((x[axis][i] - lo_[axis]) / cell_));
}

// The linked cells of the grains' bounding box; at least one grain.
template <int D, class Gamma, class Kind>
template <class Radius>
void VerletList<D, Gamma, Kind>::bin(const Coords& x, Radius radius, double skin) {
  const std::size_t n = x[0].size();
  double rmax = 0.0;
  std::array<double, D> hi;
  for (int a = 0; a < D; ++a) lo_[a] = hi[a] = x[a][0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, radius(i));
    for (int a = 0; a < D; ++a) {
      lo_[a] = std::min(lo_[a], x[a][i]);
      hi[a] = std::max(hi[a], x[a][i]);
    }
  }
  // Cells at least one interaction range wide; coarser when the grains are so spread out
  // that the grid would hold far more cells than grains (memory stays linear in n).
  cell_ = 2.0 * rmax + skin;
  for (;;) {
    for (int a = 0; a < D; ++a)
      cells_[a] = static_cast<std::int64_t>(std::floor((hi[a] - lo_[a]) / cell_)) + 1;
    if (static_cast<double>(cells_[0]) * cells_[1] * cells_[2] <=
        4.0 * static_cast<double>(n) + 64.0)
      break;
    cell_ *= 1.5;
  }
  head_.assign(static_cast<std::size_t>(cells_[0] * cells_[1] * cells_[2]), -1);
  next_.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t c = 0;
    for (int a = D - 1; a >= 0; --a) c = c * cells_[a] + cell_of(x, i, a);
    next_[i] = head_[static_cast<std::size_t>(c)];
    head_[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(i);
  }
}

// Grain pairs within reach. Generated grain by grain in index order, each grain with the later
// grains of the 3^D cells around it: the list comes out in key order after sorting each grain's
// few partners (no sort of the whole list), and the scan walks the grain arrays in the order
// the force loop reads them. A chain holds its cell's grains in decreasing index (pushed in
// increasing order), so it stops at the first grain before i.
template <int D, class Gamma, class Kind>
template <class Radius>
void VerletList<D, Gamma, Kind>::find_pairs(const Coords& x, Radius radius, double skin) {
  const std::size_t n = x[0].size();
  std::vector<Pair>& pairs = scratch_pairs_;
  pairs.clear();
  if (n > 0) bin(x, radius, skin);
  const std::array<std::int64_t, 3> m = cells_;  // locals: the pushes below may alias members
  const std::int32_t* head = head_.data();
  const std::int32_t* next = next_.data();
  for (std::size_t i = 0; i < n; ++i) {
    std::array<std::int64_t, 3> lo{0, 0, 0}, hi{0, 0, 0};  // the block of cells around i's
    for (int a = 0; a < D; ++a) {
      const std::int64_t c = cell_of(x, i, a);
      lo[a] = std::max<std::int64_t>(c - 1, 0);
      hi[a] = std::min(c + 1, m[a] - 1);
    }
    const std::size_t first = pairs.size();
    const double ri = radius(i);
    for (std::int64_t qz = lo[2]; qz <= hi[2]; ++qz)
      for (std::int64_t qy = lo[1]; qy <= hi[1]; ++qy)
        for (std::int64_t qx = lo[0]; qx <= hi[0]; ++qx)
          for (std::int32_t j = head[(qz * m[1] + qy) * m[0] + qx];
               j > static_cast<std::int32_t>(i); j = next[j]) {
            const auto sj = static_cast<std::size_t>(j);
            const double reach = ri + radius(sj) + skin;
            if (verlet_detail::distance2<D>(x, i, sj) < reach * reach)
              pairs.push_back(pair_entry(i, sj));
          }
    std::sort(pairs.begin() + static_cast<std::ptrdiff_t>(first), pairs.end(),
              [](const Pair& l, const Pair& r) { return l.j < r.j; });
  }
  verlet_detail::carry_history(pairs_, pairs);
  pairs_.swap(pairs);
}

template <int D, class Gamma, class Kind>
void VerletList<D, Gamma, Kind>::write(StateWriter& w) const {
  w.put_u64(pairs_.size());
  for (const Pair& e : pairs_) {
    w.put_u64(e.i);
    w.put_u64(e.j);
    verlet_detail::put_gamma(w, e.gamma);
    w.put_f64(e.warm);  // raw bytes: a NaN (cold start) stays a NaN
    w.put_bool(e.touching);
  }
  w.put_u64(walls_.size());
  for (const Wall& e : walls_) {
    w.put_u64(e.grain);
    w.put_u64(e.feature);
    w.put_u64(static_cast<std::uint64_t>(e.kind));
    verlet_detail::put_gamma(w, e.gamma);
    w.put_bool(e.touching);
  }
  for (const auto& v : x0_) w.put_doubles(v);
  w.put_f64(skin_);
  w.put_u64(builds_);
}

template <int D, class Gamma, class Kind>
template <class CheckFeature>
void VerletList<D, Gamma, Kind>::read_lists(StateReader& r, std::size_t grains,
                                            CheckFeature check_feature) {
  VerletList l;
  l.read_pairs(r, grains);
  l.read_walls(r, grains, check_feature);
  l.read_reference(r, grains);
  *this = std::move(l);
}

template <int D, class Gamma, class Kind>
void VerletList<D, Gamma, Kind>::read_pairs(StateReader& r, std::size_t grains) {
  using verlet_detail::key;
  // A pair: 2 u64, the spring, the warm start and a bool.
  pairs_.resize(r.get_count("neighbours.pairs", 16 + verlet_detail::kGammaBytes<Gamma> + 8 + 1));
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    Pair& e = pairs_[k];
    e.i = verlet_detail::read_index(r, "a pair's first grain", grains, "grains");
    e.j = verlet_detail::read_index(r, "a pair's second grain", grains, "grains");
    if (e.i >= e.j) r.fail("a pair's grains must be listed in increasing order");
    if (k > 0 && key(e) <= key(pairs_[k - 1]))
      r.fail("the pairs must be sorted by (i, j) without repeats (pair " + std::to_string(k) + ")");
    e.gamma = verlet_detail::get_gamma<Gamma>(r, "a pair's gamma");
    e.warm = r.get_f64("a pair's warm start");
    e.touching = r.get_bool("a pair's touching flag");
  }
}

template <int D, class Gamma, class Kind>
template <class CheckFeature>
void VerletList<D, Gamma, Kind>::read_walls(StateReader& r, std::size_t grains,
                                            CheckFeature check_feature) {
  using verlet_detail::key;
  // A wall entry: 3 u64, the spring and a bool.
  walls_.resize(r.get_count("neighbours.walls", 24 + verlet_detail::kGammaBytes<Gamma> + 1));
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    Wall& e = walls_[k];
    e.grain = verlet_detail::read_index(r, "a wall entry's grain", grains, "grains");
    const std::uint64_t feature = r.get_u64("a wall entry's feature");
    const std::uint64_t kind = r.get_u64("a wall entry's kind");
    e.kind = check_feature(r, kind, feature);
    e.feature = static_cast<std::uint32_t>(feature);
    if (k > 0 && key(e) <= key(walls_[k - 1]))
      r.fail("the wall entries must be sorted by (grain, kind, feature) without repeats (entry " +
             std::to_string(k) + ")");
    e.gamma = verlet_detail::get_gamma<Gamma>(r, "a wall entry's gamma");
    e.touching = r.get_bool("a wall entry's touching flag");
  }
}

template <int D, class Gamma, class Kind>
void VerletList<D, Gamma, Kind>::read_reference(StateReader& r, std::size_t grains) {
  static constexpr const char* kNames[3] = {"neighbours.x0", "neighbours.y0", "neighbours.z0"};
  x0_[0] = r.get_doubles(kNames[0]);
  if (!x0_[0].empty() && x0_[0].size() != grains)
    r.fail("neighbours.x0 has " + std::to_string(x0_[0].size()) + " entries, expected none or " +
           std::to_string(grains));
  for (int a = 1; a < D; ++a) x0_[a] = r.get_doubles(kNames[a], x0_[0].size());
  skin_ = r.get_f64("neighbours.skin");
  if (!(skin_ >= 0.0)) r.fail("neighbours.skin must be >= 0");
  builds_ = r.get_u64("neighbours.builds");
}

}  // namespace mushy::dem
