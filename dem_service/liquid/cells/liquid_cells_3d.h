#pragma once
// Liquid cells between spheres (thesis chapter 6): a Delaunay tetrahedralisation of the grain
// centres kept across updates, the pressure model of cell_pressure.h on it ([6.1]–[6.3], or
// with volume constancy), and the loads on the grains ([6.5], [6.7]). The 3D twin of
// LiquidCells2D, with the same call order: construct; every DEM step (or every k-th) update()
// with the grains' centres, radii and velocities, always in the same grain order (grain indices
// are the cells' vertices); then read loads(), cells(), totals(), frame(). reset() forgets the
// triangulation and the pressure history.
//
// Topology, LiquidCells3DOptions::topology = kVerify (default): every point is moved and every
// predicate (cell orientation, inner-facet empty sphere) evaluated exactly, ~3 filtered
// predicates per cell. Failed empty-sphere predicates are repaired by 2-3 / 3-2 flips (Lawson);
// the grains of failed orientations, or of facets no flip can repair, go back to their last
// certified centres and are relocated by CGAL's Delaunay move (remove + insert, local). 8 far
// bounding points (1000 × the grains' extent away) own the hull, so a change of the grains'
// hull is an inner flip too; their cells are not liquid cells. Rebuilt from scratch on the
// first update, a change of the grain count, LiquidParameters::rebuild_every_step, a grain far
// outside the box of the last rebuild, more than rebuild_fraction of the grains to relocate, or
// flips that get stuck (in 3D Lawson flips need not reach the Delaunay tetrahedralisation).
// Cospherical sets (an HCP or cubic lattice) cost nothing: ON_BOUNDARY is not a failure.
//
// kMargins (the first version): after each certified state every grain has a displacement
// budget ("margin"): as long as every grain stays within its margin of its reference position,
// no tetrahedron can invert, no facet can stop being locally Delaunay and the hull cannot stop
// being convex, so the points are just moved (O(n), no predicate). The margins are
// conservative lower bounds from the width of the point sets behind each predicate (4 points
// for orientation / hull convexity, the 5 lifted points of each pair of cells for the
// empty-sphere test). A grain past its margin is moved and its star checked exactly; if the
// check fails it is relocated. Rebuilt when more than check_fraction of the grains are past
// their margins or more than rebuild_fraction need relocating. No flips. Nearly cospherical
// sets zero their grains' margins, which is why the HCP-packed billet rebuilt at almost every
// step with it (bench/billet3d_bench.cc).
//
// Degenerate tetrahedra: the thesis's height-ratio bounds (LiquidParameters::height_ratio_min /
// _max); optional dihedral-angle bounds (off by default: the thesis states none for 3D).
// CGAL stays inside the .cc (pimpl); the input checks and the update's sequence (counting,
// timing, pressure model, loads) are liquid_cells_base.h's, shared with LiquidCells2D.
//
// Save/restore: LiquidCells2D has none (the engine's save() refuses while liquid cells are in
// use), and neither has this class. A caller restoring a DEM state should reset() it: the cells
// are then rebuilt and every cell starts at atmospheric pressure (the pressure history is lost).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "dem_service/liquid/cells/cell_pressure.h"
#include "dem_service/liquid/cells/liquid_parameters.h"
#include "dem_service/liquid/cells/topology_stats.h"
#include "dem_service/liquid/cells/vec3.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem::liquid {

// How a kept tetrahedralisation is carried to the grains' new centres.
enum class TopologyUpdate3D {
  // Every point is moved, then every predicate of the tetrahedralisation (orientation of each
  // cell, empty sphere of each inner facet, hull convexity) is evaluated exactly: about 3
  // filtered predicates per cell, a few per cent of the cells' shape computation. Only the
  // grains of failed predicates go back to their last certified centres and are relocated by
  // CGAL's Delaunay move. Cospherical or coplanar sets (an HCP packing's octahedra, the layers
  // on a flat die) cost nothing until one of their predicates really changes sign. Default.
  kVerify,
  // Per-grain displacement margins (see above): a grain within its margin is moved without any
  // predicate; a grain past it has its star checked. Cheapest when the points move far less
  // than their margins, but one nearly cospherical set zeroes the margins of its 5 grains, and
  // more than check_fraction of the grains past their margins rebuilds.
  kMargins,
};

// Choices of the 3D cells that LiquidParameters does not hold.
struct LiquidCells3DOptions {
  TopologyUpdate3D topology = TopologyUpdate3D::kVerify;
  // Tetrahedra with a dihedral angle below / above these are degenerate too. 0 / 180: off.
  double min_dihedral_deg = 0.0;
  double max_dihedral_deg = 180.0;
  // Rebuild instead of relocating when more than this fraction of the grains fail the exact
  // check in one update, in [0, 1].
  double rebuild_fraction = 0.05;
  // Rebuild at once, without exact checks, when more than this fraction of the grains are past
  // their margins, in [0, 1]: checking a star exactly costs about as much as inserting a point
  // (see bench/liquid3d_bench.cc), so checking most grains is dearer than a rebuild.
  double check_fraction = 0.25;
  // kVerify: failed empty-sphere predicates (and no failed orientation or hull one) are first
  // repaired by 2-3 / 3-2 flips (Lawson), far cheaper than relocating their grains; when the
  // flips get stuck it is rebuilt. false: relocations only.
  bool flip_repair = true;
  // kMargins only. false: no margins, every update moves all points and checks every star
  // exactly (for comparison in the benchmark; same cells).
  bool use_margins = true;

  void validate() const;  // throws std::invalid_argument naming the member
};

// What the last update did beyond TopologyStats.
struct MotionStats3D {
  // kMargins: grains past their margin, checked exactly. kVerify: grains of failed predicates.
  std::uint64_t past_margin = 0;
  std::uint64_t relocated = 0;  // of those, relocated by CGAL (their star changed)
  std::uint64_t new_cells = 0;  // cells made by relocations
  double min_margin = 0.0;      // smallest grain margin after the update (m); kVerify: 0
  // kVerify: passes over all predicates (1 when nothing changed) and predicates failed.
  std::uint64_t verify_passes = 0, failed_predicates = 0;
  double loads_seconds = 0.0;  // the [6.7]/[6.5] loads: part of TopologyStats::pressure_seconds
  std::uint64_t past_margin_total = 0, relocated_total = 0;
};

// The cells of one update as flat arrays, ready for HDF5 / XDMF ("Tetrahedron" topology whose
// connectivity indexes the grain centres) or the wire's LiquidField.
struct LiquidFrame3D {
  std::vector<std::uint32_t> vertices;  // 4 grain indices per cell
  std::vector<double> pressure;         // Pa, per cell
  std::vector<double> solid_fraction;   // per cell
  std::vector<double> volume;           // m³, tetrahedron volume per cell
  std::vector<std::uint32_t> status;  // CellStatus: 0 interior, 1 free surface, 2 hole, 3 exterior
};

class LiquidCells3D {
 public:
  explicit LiquidCells3D(const LiquidParameters& parameters,
                         const LiquidCells3DOptions& options = {});  // validates both
  ~LiquidCells3D();
  LiquidCells3D(LiquidCells3D&&) noexcept;
  LiquidCells3D& operator=(LiquidCells3D&&) noexcept;

  // centres (m), radii (m, > 0), velocities (m/s): one per grain, at least 4 grains not all on
  // one plane, no two centres equal; dt > 0 (s). Throws std::invalid_argument otherwise.
  void update(std::span<const Vec3> centres, std::span<const double> radii,
              std::span<const Vec3> velocities, double dt);

  // The same from flat arrays (x, y, z per grain), for callers with their own vector type (e.g.
  // support/vec3.h's mushy::Vec3): copies into buffers, O(n).
  void update_xyz(std::span<const double> centres_xyz, std::span<const double> radii,
                  std::span<const double> velocities_xyz, double dt);

  const CellMesh<Vec3, 4>& cells() const;
  const GrainLoads<Vec3>& loads() const;  // pressure_force [6.7], drag_force [6.5]
  const LiquidTotals& totals() const;     // counts; liquid and billet volume (active cells)
  const TopologyStats& stats() const;
  const MotionStats3D& motion_stats() const;
  const LiquidParameters& parameters() const;
  const LiquidCells3DOptions& options() const;

  // Number of liquid (active: interior + free-surface) cells; Σ liquid / Σ cell volume of them.
  std::size_t liquid_cells() const { return totals().active(); }
  double liquid_fraction() const;

  // The last update's cells; active_only drops removed (hole / exterior) cells.
  LiquidFrame3D frame(bool active_only = false) const;

  void reset();

  // The checkpoint of everything the next update() depends on (the kept tetrahedralisation in
  // CGAL's storage order, the grains' references and margins, the cells, the pressure history,
  // the loads, totals and counters), written into / read from the open section of a state file.
  // A run continued from it is bit-identical to the one that wrote it. read_state() leaves
  // this as it was when it throws.
  void write_state(StateWriter& w) const;
  void read_state(StateReader& r);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// [6.6] M_f = −8π η r³ ω per grain (the viscous moment needs ω, which update() does not take).
void viscous_moments_3d(const LiquidParameters& p, std::span<const double> radii,
                        std::span<const Vec3> omegas, std::vector<Vec3>& out);

}  // namespace mushy::dem::liquid
