#pragma once
// What one listed contact or one grain's liquid and body forces give in a 3D step, computed on
// the worker threads (one entry per list index or grain) and added into the grains in list
// order on one thread, so that the run is the same for any thread count (engine2d's
// step_loads.h, in 3D).
#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

struct PairLoad3D {
  Vec3 force;  // on grain j; grain i gets the opposite
  Vec3 torque_i, torque_j;
  double dissipation = 0.0;
  double overlap_ratio = 0.0;  // overlap over the smaller minor semi-axis
  bool touching = false;
};

struct WallLoad3D {
  Vec3 force, torque;
  double normal_force = 0.0;
  double dissipation = 0.0;
  double overlap_ratio = 0.0;
  bool touching = false;
  bool converged = true;  // an iterative wall contact that did not converge is counted
};

struct BodyLoad3D {
  Vec3 drag;                                    // [4.24, 4.25]
  Vec3 moment;                                  // [6.6]
  double drag_power = 0.0, moment_power = 0.0;  // work rates taken from the grain (W)
  bool has_drag = false, has_moment = false;
};

}  // namespace mushy::dem3d
