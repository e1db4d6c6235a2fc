#pragma once
// The liquid-pressure model on a mesh of cells, independent of how the cells were made (CGAL
// Delaunay here; anything giving cells with vertices = grains and facet neighbours later, e.g.
// for ellipses). One update:
//   classify()  degenerate / alpha removal, flood fill from outside, free surface
//   advance()   carry each cell's state over, [5.1] increments, [5.2] exchange, bulk term
//   loads()     [5.7]/[6.7] pressure forces and [5.5]/[6.5] drag per grain
//
// Which cells receive a moving grain's [5.1]/[6.1] pressure: the thesis says "the pressure of a
// cell from the flow around each moving grain". We take the cells having that grain as a
// vertex (its first ring), each evaluated at its centroid; a cell thus sums the contributions of
// its N vertex grains. Free-surface and removed cells receive nothing and hold the atmospheric
// pressure.
//
// Cell state across updates: a cell is identified by its sorted vertex grains. A cell that
// existed in the previous update (unchanged by flips) keeps its flow pressure and reference
// liquid volume; a new cell (after a flip or a rebuild) takes the mean, over its vertex grains,
// of the grains' previous mean flow pressure (over their interior cells) and volumetric strain
// (V − V_ref)/V_ref (over their active cells), so neither the pressure nor the compression
// history is lost when the topology changes. With ReferenceCarry::kConserveTotal (default) the
// new liquid cells' references are then replaced by the released reference of the cells that
// vanished or left the liquid, shared in proportion to their liquid volume, so Σ V_ref is
// conserved (the grain-strain rule stays the fallback when nothing was released). On the first
// update every cell starts at the atmospheric pressure with V_ref = its liquid volume then.
//
// Billet-wide volume constancy (LiquidParameters::global_bulk_modulus K_g > 0): the liquid L of
// all active cells against L0, that of the first update, adds −K_g (L − L0)/L0 to every active
// cell (free surface included). It is held by no cell, so no re-triangulation can forgive any
// growth. A uniform pressure's [6.7] forces cancel on every grain surrounded by cells and pull
// (suction, p < 0) or push the grains on the billet's outside, about p ∂L/∂x_i each: a sealed
// billet.
// LiquidParameters::cavitation_pressure bounds every cell's pressure from below (off by
// default).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "dem_service/liquid/cells/cell_geometry.h"
#include "dem_service/liquid/cells/liquid_parameters.h"

namespace mushy::dem {
class StateWriter;
class StateReader;
}  // namespace mushy::dem

namespace mushy::dem::liquid {

enum class CellStatus : unsigned char {
  kInterior,     // liquid whose pressure evolves
  kFreeSurface,  // liquid on the outside of what remains: held at atmospheric pressure
  kHole,         // removed (degenerate / alpha), enclosed by liquid: a wall
  kExterior,     // removed and reachable from outside the triangulation
};
constexpr bool is_active(CellStatus s) {
  return s == CellStatus::kInterior || s == CellStatus::kFreeSurface;
}

// The cells of one update. Facet j of a cell is the one opposite its vertex j.
template <class Vec, int N>
struct CellMesh {
  std::vector<std::array<int, N>> vertices;    // grain indices
  std::vector<std::array<int, N>> neighbours;  // cell across facet j; -1: outside
  std::vector<int> previous;  // index of this cell in the previous update if known, else -1
  std::vector<CellShape<Vec, N>> shape;
  std::vector<CellStatus> status;
  std::vector<double> pressure;        // P (Pa): atmospheric outside the interior
  std::vector<double> solid_fraction;  // 1 − liquid / size
  std::vector<double> volume_strain;   // (V_liquid − V_ref)/V_ref, active cells; else 0

  std::size_t size() const { return vertices.size(); }
  void clear() {
    vertices.clear();
    neighbours.clear();
    previous.clear();
    shape.clear();
    status.clear();
    pressure.clear();
    solid_fraction.clear();
    volume_strain.clear();
  }
};

template <class Vec>
struct GrainLoads {
  std::vector<Vec> pressure_force;  // [5.7]/[6.7], from the gauge pressure P − P_atm
  std::vector<Vec> drag_force;      // [5.5]/[6.5]
};

struct LiquidTotals {
  std::size_t cells = 0, interior = 0, free_surface = 0, holes = 0, exterior = 0;
  double liquid_volume = 0.0;  // Σ liquid area / volume of the active cells
  double billet_volume = 0.0;  // Σ size of the active cells (their union)
  // Volume constancy's Σ V_ref over the active cells, and how many active cells took their
  // reference from the carry-over rule (not from the same cell last update) this update.
  double reference_volume = 0.0;
  std::size_t new_reference_cells = 0;
  // LiquidParameters::global_bulk_modulus: the liquid volume L0 it holds (the active cells'
  // liquid at the first update) and the pressure −K_g (L − L0)/L0 it added to every active cell.
  double liquid_volume0 = 0.0;
  double global_pressure = 0.0;
  std::size_t cavitated = 0;  // active cells whose pressure was raised to −cavitation_pressure
  std::size_t active() const { return interior + free_surface; }
};

template <class Vec, int N>
class CellPressureModel {
 public:
  using Key = std::array<int, N>;

  // Sets mesh.status and the totals' counts; alpha_radius is used with kAlphaShape.
  static void classify(CellMesh<Vec, N>& mesh, const LiquidParameters& p, double alpha_radius,
                       LiquidTotals& totals);

  // Pressure, solid fraction and strain of every cell; remembers the state for the next call.
  // search_by_key: look cells up by their vertices when mesh.previous does not match (after a
  // rebuild); otherwise such a cell is new (made by a flip) and takes its grains' state.
  void advance(CellMesh<Vec, N>& mesh, std::span<const Vec> centres, std::span<const double> radii,
               std::span<const Vec> velocities, double dt, const LiquidParameters& p,
               bool search_by_key, LiquidTotals& totals, std::uint64_t* guard_hits);

  static void loads(const CellMesh<Vec, N>& mesh, std::span<const double> radii,
                    std::span<const Vec> velocities, const LiquidParameters& p,
                    GrainLoads<Vec>& out, std::uint64_t* guard_hits);

  void reset();

  // The history the next advance() continues from, for a checkpoint (the scratch is not kept:
  // advance() rewrites it). read() checks every length and leaves the model as it was when it
  // throws.
  void write(StateWriter& w) const;
  void read(StateReader& r);

 private:
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 0;
      for (int v : k) h = h * 0x9E3779B97F4A7C15ull + static_cast<std::size_t>(v) + 1;
      return h;
    }
  };
  int find_previous(const Key& key, int hint, bool search_by_key);
  // advance()'s steps, in order (cell_pressure.cc).
  void start_grain_set(std::size_t grains);
  void carry_state_over(const CellMesh<Vec, N>& mesh, double p_atm, bool search_by_key);
  void take_grains_state(const CellMesh<Vec, N>& mesh, std::size_t c, double p_atm);
  void share_released_reference(const CellMesh<Vec, N>& mesh, const LiquidParameters& p);
  void floor_references(const CellMesh<Vec, N>& mesh, const LiquidParameters& p,
                        LiquidTotals& totals);
  void flow_increments(const CellMesh<Vec, N>& mesh, std::span<const Vec> centres,
                       std::span<const double> radii, std::span<const Vec> velocities,
                       const LiquidParameters& p, std::uint64_t* guard_hits);
  void exchange_between_cells(const LiquidParameters& p, double dt);
  void cell_pressures(CellMesh<Vec, N>& mesh, const LiquidParameters& p,
                      LiquidTotals& totals) const;
  void billet_pressure(CellMesh<Vec, N>& mesh, const LiquidParameters& p, LiquidTotals& totals);
  void remember(const CellMesh<Vec, N>& mesh, std::size_t grains);

  std::vector<Key> prev_key_;
  std::vector<double> prev_flow_, prev_ref_;  // prev_ref_ <= 0: no state kept
  std::vector<double> grain_flow_, grain_strain_;
  std::vector<int> grain_flow_n_, grain_strain_n_;
  std::unordered_map<Key, int, KeyHash> prev_index_;
  bool index_built_ = false;
  double liquid0_ = -1.0;  // L0 of the global bulk term; < 0: not yet taken
  // Scratch reused across calls.
  std::vector<Key> key_, masked_;
  std::vector<std::array<double, N>> open_;
  std::vector<double> flow_, ref_, size_, increment_, scratch_, start_;
  std::vector<char> held_, fresh_, used_;
};

}  // namespace mushy::dem::liquid
