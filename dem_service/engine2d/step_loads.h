#pragma once
// What one listed contact or one grain's drag gives in a step, computed on the worker threads
// (one entry per list index) and summed into the grains in list order on one thread, so the
// sums, and with them the run, are the same for any thread count.
#include "support/vec2.h"

namespace mushy::dem {

struct PairLoad {
  Vec2 force;  // on grain j; grain i gets the opposite
  double torque_i = 0.0, torque_j = 0.0;
  double dissipation = 0.0;
  double overlap_ratio = 0.0;  // overlap over the smaller minor semi-axis
  bool touching = false;
};

struct WallLoad {
  Vec2 force;
  double torque = 0.0;
  double normal_force = 0.0;
  double dissipation = 0.0;
  double overlap_ratio = 0.0;
  bool touching = false;
};

struct DragLoad {
  Vec2 force;
  double power = 0.0;   // the work rate drag takes from the grain (W)
  bool active = false;  // the grain moves relative to the liquid
};

}  // namespace mushy::dem
