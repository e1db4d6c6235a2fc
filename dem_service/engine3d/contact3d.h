#pragma once
// The contact record every 3D geometry routine returns: the shapes/3d/ record itself (touching,
// overlap, normal from body 1 into body 2 — wall: from the wall into the grain —, point,
// converged, iterations), so kernels pass the geometry's answer through unchanged. Contact laws
// see only this record, never the shapes.
#include <cstdint>

#include "dem_service/common/geometry_counters.h"
#include "dem_service/engine3d/math3d.h"
#include "dem_service/shapes/3d/contact3d.h"

namespace mushy::dem3d {

using Contact3D = ::mushy::dem::Contact3D;

using GeometryCounters3D = dem::GeometryCounters;  // common/geometry_counters.h

}  // namespace mushy::dem3d
