#include "dem_service/neighbours/neighbour_list3d.h"

#include <algorithm>
#include <string>

#include "dem_service/neighbours/verlet_list_impl.h"

namespace mushy::dem {
template class VerletList<3, Vec3, dem3d::WallKind3D>;
}  // namespace mushy::dem

namespace mushy::dem3d {
namespace {

double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double s = std::clamp(dot(p - a, d) / norm2(d), 0.0, 1.0);
  return norm(p - (a + d * s));
}

// Checks a wall entry's kind and feature against the walls of the file; returns the kind.
WallKind3D check_feature(dem::StateReader& r, std::uint64_t kind, std::uint64_t feature,
                         std::size_t dies, std::size_t segments, std::size_t nodes) {
  if (kind > static_cast<std::uint64_t>(WallKind3D::kRing))
    r.fail("a wall entry's kind = " + std::to_string(kind) +
           ": must be 0 (die plane), 1 (profile segment) or 2 (profile ring)");
  const auto k = static_cast<WallKind3D>(kind);
  const std::size_t limit = k == WallKind3D::kPlane     ? dies
                            : k == WallKind3D::kSegment ? segments
                                                        : nodes;
  if (feature >= limit)
    r.fail("a wall entry's feature = " + std::to_string(feature) + ": must be below " +
           std::to_string(limit) +
           (k == WallKind3D::kPlane     ? " (dies)"
            : k == WallKind3D::kSegment ? " (profile segments)"
                                        : " (profile nodes)"));
  // Ring edges are interior (reflex) nodes: the engine gives their force to both segments.
  // (A profile has at least 2 nodes, so nodes - 2 does not wrap.)
  if (k == WallKind3D::kRing && (feature == 0 || feature + 1 >= nodes))
    r.fail("a ring-edge wall entry's feature = " + std::to_string(feature) +
           ": must be an interior profile node (1 to " + std::to_string(nodes - 2) + ")");
  return k;
}

}  // namespace

void NeighbourList3D::build(const Particles3D& p, const RevolvedProfile* profile,
                            const DiePlanes3D& dies, double skin) {
  rebuild(
      {p.x, p.y, p.z}, [&p](std::size_t i) { return p.bounding_radius(i); }, skin,
      [&](std::vector<WallEntry3D>& walls) { find_walls(p, profile, dies, skin, walls); });
}

// Grain-wall candidates, generated in key order (grain, kind, feature).
void NeighbourList3D::find_walls(const Particles3D& p, const RevolvedProfile* profile,
                                 const DiePlanes3D& dies, double skin,
                                 std::vector<WallEntry3D>& walls) {
  const std::size_t segments = profile ? profile->segments() : 0;
  std::vector<std::uint32_t> reflex;
  for (std::size_t k = 0; profile && k < profile->nodes(); ++k)
    if (profile->reflex(k)) reflex.push_back(static_cast<std::uint32_t>(k));
  for (std::size_t i = 0; i < p.size(); ++i) {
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
}

void NeighbourList3D::read(dem::StateReader& r, std::size_t grains, std::size_t dies,
                           std::size_t segments, std::size_t nodes) {
  read_lists(r, grains, [&](dem::StateReader& rr, std::uint64_t kind, std::uint64_t feature) {
    return check_feature(rr, kind, feature, dies, segments, nodes);
  });
}

}  // namespace mushy::dem3d
