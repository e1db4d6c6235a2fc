#pragma once
// The capsule-magnet interface as the DEM sees it: a closed polygon (counter-clockwise, so the
// left normal of every edge points into the cavity) whose nodes move linearly in time from the
// state of one FEM increment to the next (spec section 9: our choice of interpolation).
#include <cstddef>
#include <vector>

#include "dem_service/state/state_file.h"
#include "support/vec2.h"

namespace mushy::dem {

class WallPolygon {
 public:
  WallPolygon() = default;
  // Throws std::invalid_argument for fewer than 3 nodes or a clockwise / degenerate polygon.
  explicit WallPolygon(std::vector<Vec2> nodes);

  // Start a motion: from the current nodes to `target` over `duration` seconds from `t0`.
  void begin_motion(const std::vector<Vec2>& target, double t0, double duration);
  // Place the nodes at time t of the current motion (clamped to its end).
  void move_to(double t);
  // Finish the motion exactly at the target (no round-off drift across increments).
  void end_motion();

  std::size_t size() const { return nodes_.size(); }
  const std::vector<Vec2>& nodes() const { return nodes_; }
  Vec2 node(std::size_t i) const { return nodes_[i]; }
  Vec2 node_velocity(std::size_t i) const { return velocity_.empty() ? Vec2{} : velocity_[i]; }
  // The nodes' velocities in the motion under way; moving() is false at rest (no motion begun).
  const std::vector<Vec2>& velocities() const { return velocity_; }
  bool moving() const { return !velocity_.empty(); }
  // Edge e runs from node e to node e+1 (cyclic).
  Vec2 edge_start(std::size_t e) const { return nodes_[e]; }
  Vec2 edge_end(std::size_t e) const { return nodes_[(e + 1) % nodes_.size()]; }
  Vec2 inward_normal(std::size_t e) const;
  // Velocity of the wall at a point of edge e (linear between its nodes).
  Vec2 edge_velocity(std::size_t e, Vec2 point) const;
  // Corners that point into the cavity (interior angle above 180°): only these need a vertex
  // contact; every other corner is covered by its two edges.
  bool reflex(std::size_t i) const;

  double area() const;  // shoelace
  double perimeter() const;
  bool contains(Vec2 p) const;  // even-odd rule
  void bounds(Vec2& lo, Vec2& hi) const;
  // Largest node displacement since the last call to mark() (drives neighbour rebuilds).
  double displacement_since_mark() const;
  void mark();

  // Checkpoint: nodes, the motion under way (if any) and the rebuild mark. read() checks the
  // sizes and leaves the polygon unchanged when it throws.
  void write(StateWriter& w) const;
  void read(StateReader& r);

 private:
  std::vector<Vec2> nodes_, start_, target_, velocity_, marked_;
  double t0_ = 0.0, duration_ = 0.0;
};

// Signed area of a polygon (positive when counter-clockwise).
double signed_area(const std::vector<Vec2>& poly);

}  // namespace mushy::dem
