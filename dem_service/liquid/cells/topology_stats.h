#pragma once
// What the last update did to the triangulation and what each part cost.
#include <cstdint>

namespace mushy::dem::liquid {

struct TopologyStats {
  // The last update.
  bool rebuilt = false;             // rebuilt from scratch (else points moved in place)
  const char* rebuild_reason = "";  // why, if rebuilt
  std::uint64_t flips = 0;          // flips that restored the Delaunay property in place
  std::uint64_t relocated = 0;      // vertices moved by CGAL's Delaunay move (could invert a cell)
  double triangulation_seconds = 0.0;  // move / flip / rebuild and reading the cells out
  double geometry_seconds = 0.0;       // cell shapes, degeneracy, free surface
  double pressure_seconds = 0.0;       // state carry-over, [5.1], exchange, loads

  // Since construction (or reset()).
  std::uint64_t updates = 0, rebuilds = 0, moves = 0, flips_total = 0, relocated_total = 0;
  std::uint64_t reynolds_guard_hits = 0;  // [5.1]/[5.5] evaluations past reynolds_limit
  double triangulation_seconds_total = 0.0, geometry_seconds_total = 0.0,
         pressure_seconds_total = 0.0;
};

}  // namespace mushy::dem::liquid
