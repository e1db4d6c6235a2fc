#pragma once
// The 3D Verlet lists (verlet_list.h): grains bounded by spheres of their larger semi-axis, and
// the walls' features: the die planes, and the revolved interface profile's segments and the
// rings of its nodes that point into the cavity.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/neighbours/verlet_list.h"
#include "dem_service/particles/particles3d.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/revolved_profile.h"

namespace mushy::dem3d {

enum class WallKind3D : std::uint8_t { kPlane, kSegment, kRing };

// gamma: the tangential spring history [4.20]; a wall entry's feature: the die index (kPlane),
// segment (kSegment) or node (kRing).
using PairEntry3D = dem::PairEntryOf<Vec3>;
using WallEntry3D = dem::WallEntryOf<WallKind3D, Vec3>;

}  // namespace mushy::dem3d

namespace mushy::dem {
extern template class VerletList<3, Vec3, dem3d::WallKind3D>;
}  // namespace mushy::dem

namespace mushy::dem3d {

class NeighbourList3D : public dem::VerletList<3, Vec3, WallKind3D> {
 public:
  // skin: absolute distance (m) added to the bounding radii. profile may be null or empty.
  void build(const Particles3D& p, const RevolvedProfile* profile, const DiePlanes3D& dies,
             double skin);
  // True once some grain has moved by more than half the skin since the build, or a grain and
  // a wall together by more than the whole skin.
  bool needs_rebuild(const Particles3D& p, double wall_displacement) const {
    return moved_past_skin({p.x, p.y, p.z}, wall_displacement);
  }

  // Checkpoint (write() is the shared one): read() checks every index against the grains and
  // the walls' features and the lists' key order, and replaces *this only when all is read.
  void read(dem::StateReader& r, std::size_t grains, std::size_t dies, std::size_t segments,
            std::size_t nodes);

 private:
  static void find_walls(const Particles3D& p, const RevolvedProfile* profile,
                         const DiePlanes3D& dies, double skin, std::vector<WallEntry3D>& walls);
};

}  // namespace mushy::dem3d
