#pragma once
// An axisymmetric wall: the surface of revolution about z of a meridian polyline of nodes
// (r_k, z_k), r ≥ 0 (the interface of an axisymmetric FEM run). Each segment revolves into a
// frustum (a cone, a cylinder or an annulus). The polyline runs counter-clockwise in the (r, z)
// half-plane, so the left normal of every segment points into the cavity (the grains' side),
// as the 2D wall polygon does. It is open: end nodes on the axis close it there, and a profile
// that stops off the axis (e.g. the side of a cylinder between dies) leaves that end to the dies.
//
// Accuracy: the frustum surface is exact for the polyline; between the FEM's nodes the true
// interface is approximated by chords (error ≈ h²κ/8 for node spacing h, curvature κ).
// The nodes move linearly in time within an advance (begin_motion → move_to → end_motion).
#include <cstddef>
#include <vector>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/state/state_file.h"
#include "support/vec2.h"

namespace mushy::dem3d {

// A point of space in the meridian half-plane: ρ = √(x² + y²), z, and the radial unit vector
// (taken as +x on the axis, where every azimuth is equally near).
struct Meridian {
  Vec2 rz;
  Vec3 radial;
};
inline Meridian meridian(Vec3 c) {
  const double rho = std::hypot(c.x, c.y);
  return {{rho, c.z}, rho > 0.0 ? Vec3{c.x / rho, c.y / rho, 0.0} : Vec3{1.0, 0.0, 0.0}};
}
// A meridian-plane direction (d_r, d_z) at the azimuth of `m`, in space.
inline Vec3 lift(const Meridian& m, Vec2 d) {
  return m.radial * d.x + Vec3{0.0, 0.0, d.y};
}

class RevolvedProfile {
 public:
  RevolvedProfile() = default;
  // Throws std::invalid_argument for fewer than 2 nodes, a node with r < 0 or non-finite, or a
  // zero-length segment.
  explicit RevolvedProfile(std::vector<Vec2> nodes);

  bool empty() const { return nodes_.empty(); }
  std::size_t nodes() const { return nodes_.size(); }
  std::size_t segments() const { return nodes_.empty() ? 0 : nodes_.size() - 1; }
  const std::vector<Vec2>& node_list() const { return nodes_; }
  Vec2 node(std::size_t k) const { return nodes_[k]; }
  Vec2 node_velocity(std::size_t k) const { return velocity_.empty() ? Vec2{} : velocity_[k]; }
  // The nodes' velocities in the motion under way; moving() is false at rest (no motion begun).
  const std::vector<Vec2>& velocities() const { return velocity_; }
  bool moving() const { return !velocity_.empty(); }
  // Segment s runs from node s to node s+1; its inward (left) unit normal in (r, z).
  Vec2 inward_normal(std::size_t s) const;
  // Velocity (in (r, z)) of the wall at parameter t ∈ [0, 1] along segment s.
  Vec2 segment_velocity(std::size_t s, double t) const;
  // Interior nodes where the cavity's wall turns into it (a ring edge a grain can touch without
  // touching either frustum's face): only these need a node contact, as in 2D.
  bool reflex(std::size_t k) const;
  // Whether a meridian point is inside the cavity: closed along the axis at the ends, even-odd.
  bool contains(Vec2 rz) const;
  // Volume enclosed by the revolved polyline closed through the axis (Pappus), optionally
  // clipped to the slab zlo ≤ z ≤ zhi (the dies).
  double volume(double zlo = -1e300, double zhi = 1e300) const;
  void bounds(Vec2& lo, Vec2& hi) const;
  // Lateral area of frustum s: π (r_s + r_{s+1}) |segment| (an annulus, a cylinder, a cone;
  // zero for a segment along the axis).
  double segment_area(std::size_t s) const;

  void begin_motion(const std::vector<Vec2>& target, double t0, double duration);
  void move_to(double t);
  void end_motion();
  double displacement_since_mark() const;
  void mark();

  // Checkpoint (state_file.h): nodes, the motion under way (if any) and the rebuild mark.
  // read() validates the nodes as the constructor does and replaces *this only when all is read.
  void write(dem::StateWriter& w) const;
  void read(dem::StateReader& r);

 private:
  std::vector<Vec2> closed_polygon() const;
  std::vector<Vec2> nodes_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 0.0;
};

}  // namespace mushy::dem3d
