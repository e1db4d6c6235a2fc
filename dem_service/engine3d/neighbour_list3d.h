#pragma once
// Verlet lists built from a linked-cell grid in 3D: every pair whose bounding spheres come
// within a skin of each other, and every grain-wall feature within the skin. The contact
// history (tangential spring, warm start) lives in the entries and is carried across rebuilds
// by a merge of the old and new lists (both sorted by key), so the hot loop never looks
// anything up.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/particles/particles3d.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/revolved_profile.h"

namespace mushy::dem3d {

struct PairEntry3D {
  std::uint32_t i = 0, j = 0;  // i < j
  Vec3 gamma;                  // tangential spring history [4.20]
  double warm = std::nan("");  // warm start of an iterative contact method
  bool touching = false;
};

enum class WallKind3D : std::uint8_t { kPlane, kSegment, kRing };

struct WallEntry3D {
  std::uint32_t grain = 0;
  std::uint32_t feature = 0;  // die index (kPlane), segment (kSegment) or node (kRing)
  WallKind3D kind = WallKind3D::kPlane;
  Vec3 gamma;
  bool touching = false;
};

class NeighbourList3D {
 public:
  // skin: absolute distance (m) added to the bounding radii. profile may be null or empty.
  void build(const Particles3D& p, const RevolvedProfile* profile, const DiePlanes3D& dies,
             double skin);
  // True once some grain has moved by more than half the skin since the build, or a grain and
  // a wall together by more than the whole skin.
  bool needs_rebuild(const Particles3D& p, double wall_displacement) const;
  void clear_history();
  void invalidate() { x0_.clear(); }  // the next needs_rebuild() says yes (radii changed)

  std::vector<PairEntry3D>& pairs() { return pairs_; }
  const std::vector<PairEntry3D>& pairs() const { return pairs_; }
  std::vector<WallEntry3D>& walls() { return walls_; }
  const std::vector<WallEntry3D>& walls() const { return walls_; }
  std::uint64_t builds() const { return builds_; }
  double skin() const { return skin_; }
  // Heap bytes held (lists, reference positions, cells).
  std::size_t memory_bytes() const;

  // Checkpoint (state_file.h): the lists with their contact histories, the reference positions
  // of the last build, the skin and the build count (the cell grid is scratch). read() checks
  // every index against the grains and the walls' features and the lists' key order, and
  // replaces *this only when all is read.
  void write(dem::StateWriter& w) const;
  void read(dem::StateReader& r, std::size_t grains, std::size_t dies, std::size_t segments,
            std::size_t nodes);

 private:
  void build_pairs(const Particles3D& p, double skin);
  void build_walls(const Particles3D& p, const RevolvedProfile* profile, const DiePlanes3D& dies,
                   double skin);
  std::vector<PairEntry3D> pairs_, scratch_pairs_;
  std::vector<WallEntry3D> walls_, scratch_walls_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<std::int32_t> head_, next_;
  double skin_ = 0.0;
  std::uint64_t builds_ = 0;
};

}  // namespace mushy::dem3d
