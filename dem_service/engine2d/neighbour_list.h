#pragma once
// Verlet lists built from a linked-cell grid: every pair whose bounding circles come within a
// skin of each other, and every grain-wall feature within the skin. Contact history lives in
// the list entries and is carried across rebuilds, so the hot loop never looks anything up.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem_service/particles/particles.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/wall_polygon.h"

namespace mushy::dem {

struct PairEntry {
  std::uint32_t i = 0, j = 0;
  double gamma = 0.0;          // tangential spring history
  double warm = std::nan("");  // warm start of the contact-geometry iteration
  bool touching = false;
};

enum class WallKind : std::uint8_t { kEdge, kVertex, kPlane };

struct WallEntry {
  std::uint32_t grain = 0;
  std::uint32_t feature = 0;  // edge index, node index (kVertex) or die index (kPlane)
  WallKind kind = WallKind::kEdge;
  double gamma = 0.0;
  bool touching = false;
};

class NeighbourList {
 public:
  // skin: absolute distance (m) added to the bounding radii.
  // wall: the interface polygon, or null when there is none (a billet between dies).
  void build(const Particles& p, const WallPolygon* wall, const DiePlanes& dies, double skin);
  // True once some grain has moved by more than half the skin, or a grain and a wall together
  // by more than the whole skin. wall_displacement: the walls' largest move since the build.
  bool needs_rebuild(const Particles& p, double wall_displacement) const;
  // Forget every contact (history and warm starts): used after packing.
  void clear_history();

  std::vector<PairEntry>& pairs() { return pairs_; }
  const std::vector<PairEntry>& pairs() const { return pairs_; }
  std::vector<WallEntry>& walls() { return walls_; }
  const std::vector<WallEntry>& walls() const { return walls_; }
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }

  // Checkpoint: the entries with their history, the build's reference positions, the skin and
  // the build count. read() checks every index against `grains` and `wall_nodes` (edges and
  // corners) and `dies`, and leaves the list unchanged when it throws.
  void write(StateWriter& w) const;
  void read(StateReader& r, std::size_t grains, std::size_t wall_nodes, std::size_t dies);

 private:
  void build_pairs(const Particles& p, double skin);
  void build_walls(const Particles& p, const WallPolygon* wall, const DiePlanes& dies, double skin);
  std::vector<PairEntry> pairs_;
  std::vector<WallEntry> walls_;
  std::vector<double> x0_, y0_;
  // Linked cells, kept to reuse their memory.
  std::vector<std::int32_t> head_, next_;
  double skin_ = 0.0;
  std::uint64_t builds_ = 0;
};

}  // namespace mushy::dem
