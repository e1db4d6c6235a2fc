#pragma once
// The Verlet lists of both dimensions, written once: every grain pair whose bounding circles or
// spheres come within a skin of each other (from a linked-cell grid), and every grain-wall
// feature within the skin. The contact history lives in the entries and is carried across
// rebuilds by a merge of the old and new lists (both sorted by key), so the hot loop never
// looks anything up. What the wall features are is the dimension's: the 2D list
// (neighbour_list2d.h) and the 3D list (neighbour_list3d.h) derive from this one, find their
// walls' features, and check them when a checkpoint is read.
//
// D: 2 or 3 axes; Gamma: the tangential spring history (double or Vec3); Kind: the enum of the
// dimension's wall feature kinds. Defined in verlet_list_impl.h, instantiated by the two lists.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dem_service/neighbours/pair_entry.h"
#include "dem_service/neighbours/wall_entry.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem {

template <int D, class Gamma, class Kind>
class VerletList {
 public:
  using Pair = PairEntryOf<Gamma>;
  using Wall = WallEntryOf<Kind, Gamma>;
  // The grains' centres, one span per axis (x, y[, z]).
  using Coords = std::array<std::span<const double>, D>;

  // Forget every contact (history and warm starts): used after packing.
  void clear_history();
  // The next needs_rebuild() says yes (the radii changed).
  void invalidate();

  std::vector<Pair>& pairs() { return pairs_; }
  const std::vector<Pair>& pairs() const { return pairs_; }
  std::vector<Wall>& walls() { return walls_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }
  // Heap bytes held (lists, reference positions, cells).
  std::size_t memory_bytes() const;

  // Checkpoint (state_file.h): the lists with their contact histories, the reference positions
  // of the last build, the skin and the build count (the cell grid is scratch).
  void write(StateWriter& w) const;

 protected:
  // True once some grain has moved by more than half the skin since the build, or a grain and
  // a wall together by more than the whole skin (wall_displacement: the walls' largest move).
  bool moved_past_skin(const Coords& x, double wall_displacement) const;
  // skin: absolute distance (m) added to the bounding radii, radius(i) a grain's bounding
  // radius. find_walls(std::vector<Wall>&) appends the candidate features in key order
  // (grain, kind, feature).
  template <class Radius, class FindWalls>
  void rebuild(const Coords& x, Radius radius, double skin, FindWalls find_walls);
  // Reads what write() wrote, checking every grain index against `grains` and the lists' key
  // order; check_feature(kind, feature) returns the kind read as a Kind after checking both
  // against the dimension's walls (StateReader::fail otherwise). Replaces the lists only when
  // all is read.
  template <class CheckFeature>
  void read_lists(StateReader& r, std::size_t grains, CheckFeature check_feature);

  static Pair pair_entry(std::size_t i, std::size_t j);
  static Wall wall_entry(std::size_t grain, std::size_t feature, Kind kind);

 private:
  template <class Radius>
  void bin(const Coords& x, Radius radius, double skin);
  template <class Radius>
  void find_pairs(const Coords& x, Radius radius, double skin);
  std::int64_t cell_of(const Coords& x, std::size_t i, int axis) const;
  void read_pairs(StateReader& r, std::size_t grains);
  template <class CheckFeature>
  void read_walls(StateReader& r, std::size_t grains, CheckFeature check_feature);
  void read_reference(StateReader& r, std::size_t grains);

  std::vector<Pair> pairs_, scratch_pairs_;
  std::vector<Wall> walls_, scratch_walls_;
  std::array<std::vector<double>, D> x0_;  // the grains' centres at the last build
  // The linked cells of the last build (scratch, kept for its memory): the first grain of each
  // cell and the next one of each grain; the grid's corner, cell size and cells per axis (a
  // plane-strain grid is one cell deep).
  std::vector<std::int32_t> head_, next_;
  std::array<double, D> lo_{};
  double cell_ = 0.0;
  std::array<std::int64_t, 3> cells_{1, 1, 1};
  double skin_ = 0.0;
  std::uint64_t builds_ = 0;
};

}  // namespace mushy::dem
