#pragma once
// Liquid cells between discs (thesis chapter 5): a Delaunay triangulation of the grain centres
// kept across updates, the pressure model of cell_pressure.h on it, and the loads on the grains.
//
// Call order: construct with the parameters; every DEM step (or every k-th), update() with the
// grains' centres, radii and velocities, always in the same grain order (grain indices are the
// cells' vertices); then read loads() (add them to the grains' forces), cells() and totals()
// for output. reset() forgets the triangulation and the pressure history.
//
// Topology: the first update builds the triangulation; later ones move every vertex to its new
// centre and check the triangulation by exact predicates (as LiquidCells3D's kVerify): each
// cell's orientation once; the grains of inverted cells go back to their last centres until no
// cell is inverted. Reflex hull vertices leave the hull by flips; Lawson edge flips restore the
// empty-circle property (one in-circle predicate per inner edge when nothing changed); the
// grains sent back are then removed and inserted again at their centres. The checks run on
// flat copies of the cells in CGAL's storage order (streamed, not pointer-chased), and after
// an update only the cells at the vertices whose stars changed are read again (all of them if
// the faces' numbering moved, e.g. after a hull flip). The cells are thus exactly those of a
// fresh Delaunay triangulation of the centres (where four or more are exactly cocircular, the
// diagonal kept may be another than a fresh one's). Rebuilt when the hull cannot be made convex by
// flips or the flips do not end (neither seen in practice). Cost: bench/liquid2d_bench.cc.
// CGAL stays inside the .cc (pimpl); the input checks and the update's sequence (counting,
// timing, pressure model, loads) are liquid_cells_base.h's, shared with LiquidCells3D.
#include <memory>
#include <span>

#include "dem_service/liquid/cells/cell_pressure.h"
#include "dem_service/liquid/cells/liquid_parameters.h"
#include "dem_service/liquid/cells/topology_stats.h"
#include "dem_service/state/state_file.h"
#include "support/vec2.h"

namespace mushy::dem::liquid {

class LiquidCells2D {
 public:
  explicit LiquidCells2D(const LiquidParameters& parameters);  // validates them
  ~LiquidCells2D();
  LiquidCells2D(LiquidCells2D&&) noexcept;
  LiquidCells2D& operator=(LiquidCells2D&&) noexcept;

  // centres (m), radii (m, > 0), velocities (m/s): one per grain, at least 3 grains not all on
  // one line, no two centres equal; dt > 0 (s). Throws std::invalid_argument otherwise.
  void update(std::span<const Vec2> centres, std::span<const double> radii,
              std::span<const Vec2> velocities, double dt);

  const CellMesh<Vec2, 3>& cells() const;
  const GrainLoads<Vec2>& loads() const;
  const LiquidTotals& totals() const;
  const TopologyStats& stats() const;
  const LiquidParameters& parameters() const;

  void reset();

  // The checkpoint of everything the next update() depends on (the kept triangulation in CGAL's
  // storage order, the cells, the pressure history, the loads, totals and counters), written
  // into / read from the open section of a state file. A run continued from it is bit-identical
  // to the one that wrote it. read_state() leaves this as it was when it throws.
  void write_state(StateWriter& w) const;
  void read_state(StateReader& r);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mushy::dem::liquid
