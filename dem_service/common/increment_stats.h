#pragma once
// What one advance() saw, accumulated over its steps, both engines; the 3D engine adds the
// split of the wall force between its dies and its profile (engine3d/engine3d.h).
#include <cstdint>
#include <vector>

#include "dem_service/common/geometry_counters.h"
#include "dem_service/common/timings.h"

namespace mushy::dem {

struct IncrementStats {
  std::uint64_t steps = 0;
  double time_step = 0.0;
  double max_overlap = 0.0;      // largest over the increment, fraction of b
  double dissipated = 0.0;       // J, by dashpots and sliding (3D: and drag)
  double mean_wall_force = 0.0;  // N, time average of Σ normal forces on all walls
  // N per interface segment (2D: edge e, node e → node e+1; 3D: frustum e of the meridian),
  // time averaged like mean_wall_force; a contact at a corner gives half its force to each of
  // its two segments. Empty without an interface (billet).
  std::vector<double> segment_force;
  GeometryCounters geometry;
  std::uint64_t drag_guard_hits = 0;  // grain-steps past the Reynolds limit of [2.6] (2D)
  Timings timings;
  double triangulation_time = 0.0;  // s, liquid cells (part of timings.liquid)
};

}  // namespace mushy::dem
