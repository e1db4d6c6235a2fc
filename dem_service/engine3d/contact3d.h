#pragma once
// The contact record every 3D geometry routine returns: the shapes/3d/ record itself (touching,
// overlap, normal from body 1 into body 2 — wall: from the wall into the grain —, point,
// converged, iterations), so kernels pass the geometry's answer through unchanged. Contact laws
// see only this record, never the shapes.
#include <cstdint>

#include "dem_service/engine3d/math3d.h"
#include "dem_service/shapes/3d/contact3d.h"

namespace mushy::dem3d {

using Contact3D = ::mushy::dem::Contact3D;

// Counts of one step (or run) of contact geometry. Nothing that fails is dropped: the record of a
// failed iteration (or of its fallback) is still used, and counted here.
struct GeometryCounters3D {
  std::uint64_t evaluations = 0;        // grain-grain geometry calls (past the bounding spheres)
  std::uint64_t failures = 0;           // the chosen pair method did not converge
  std::uint64_t fallback_failures = 0;  // its fallback (common normal → Perram–Wertheim) neither
  std::uint64_t wall_failures = 0;      // an iterative wall contact (frustum, ring) did not

  GeometryCounters3D& operator+=(const GeometryCounters3D& o) {
    evaluations += o.evaluations;
    failures += o.failures;
    fallback_failures += o.fallback_failures;
    wall_failures += o.wall_failures;
    return *this;
  }
};

}  // namespace mushy::dem3d
