#pragma once
// The plane-strain Verlet lists (verlet_list.h): grains bounded by circles of their major
// semi-axis, and the walls' features: the interface polygon's edges and the corners that point
// into the cavity, and the die planes.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem_service/neighbours/verlet_list.h"
#include "dem_service/particles/particles.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/wall_polygon.h"

namespace mushy::dem {

enum class WallKind : std::uint8_t { kEdge, kVertex, kPlane };

// feature: the edge index (kEdge), node index (kVertex) or die index (kPlane).
using PairEntry = PairEntryOf<double>;
using WallEntry = WallEntryOf<WallKind, double>;

extern template class VerletList<2, double, WallKind>;

class NeighbourList : public VerletList<2, double, WallKind> {
 public:
  // skin: absolute distance (m) added to the bounding radii.
  // wall: the interface polygon, or null when there is none (a billet between dies).
  void build(const Particles& p, const WallPolygon* wall, const DiePlanes& dies, double skin);
  // True once some grain has moved by more than half the skin, or a grain and a wall together
  // by more than the whole skin. wall_displacement: the walls' largest move since the build.
  bool needs_rebuild(const Particles& p, double wall_displacement) const {
    return moved_past_skin({p.x, p.y}, wall_displacement);
  }

  // Checkpoint (write() is the shared one): read() checks every index against `grains` and
  // `wall_nodes` (edges and corners) and `dies`, and leaves the list unchanged when it throws.
  void read(StateReader& r, std::size_t grains, std::size_t wall_nodes, std::size_t dies);

 private:
  static void find_walls(const Particles& p, const WallPolygon* wall, const DiePlanes& dies,
                         double skin, std::vector<WallEntry>& walls);
};

}  // namespace mushy::dem
