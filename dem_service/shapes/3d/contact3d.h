#pragma once
// The contact record every 3D geometry routine returns (the 3D twin of Contact2D). Contact laws
// see only this record, never the shapes, so one law serves spheres, spheroids and walls.
#include "dem_service/shapes/2d/contact2d.h"  // GeometryOptions, shared with the 2D routines
#include "support/vec3.h"

namespace mushy::dem {

struct Contact3D {
  bool touching = false;  // overlap > 0
  double overlap = 0.0;   // virtual overlap δ along the normal (> 0 penetrating, < 0 a gap)
  Vec3 normal;            // unit normal from body 1 into body 2 (pair i,j: i toward j;
                          // wall: from the wall into the grain)
  Vec3 point;             // midpoint of the two surface points on the normal line
  bool converged = true;  // false => the caller counts a failure and may fall back
  int iterations = 0;     // iterations of the method (0 for closed forms)
};

// GeometryOptions (contact2d.h) is used unchanged: max_iterations and tolerance (on the angle
// between the two normals for the common normal, on λ for Perram–Wertheim, on the azimuth for
// the frustum wall), secant_acceleration for the common normal's alternation.

}  // namespace mushy::dem
