#pragma once
// The contact record every 3D geometry routine returns (mirrors the 2D Contact2D). Contact laws
// see only this record, never the shapes.
#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

struct Contact3D {
  bool touching = false;  // overlap > 0
  double overlap = 0.0;   // δ along the normal (> 0 penetrating, < 0 a gap)
  Vec3 normal;            // unit, from body 1 into body 2 (wall: from the wall into the grain)
  Vec3 point;             // midpoint of the two surface points on the normal line
  bool converged = true;  // false => the caller counts a failure
  int iterations = 0;     // of an iterative method (0 for closed forms)
};

struct GeometryCounters3D {
  unsigned long long evaluations = 0;
  unsigned long long failures = 0;
};

}  // namespace mushy::dem3d
