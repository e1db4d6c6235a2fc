#pragma once
// Direct upsetting of an unencapsulated mushy billet of spheres between two flat dies, with the
// liquid's pressure between the grains (thesis chapter 6; models.md sections 6 and 8): the 3D
// case of issue 6 at the engine level, no FEM.
//
//   Billet3D b(params);         validates; nothing runs yet
//   b.pack();                   spheres packed in the cylinder (walls: dies + side), the side
//                               removed, settled, the liquid cells built on the centres
//   or b.pack_from(grains);     the same from grains packed elsewhere (one packing, two billets)
//   b.upset();                  the upper die moves down at die_speed to final_reduction in
//                               `increments` equal increments; one record per increment
//   b.history(), b.engine(), b.cells()
//
// Each DEM step (every update_interval-th step for the cells, a knob) the liquid cells are
// updated from the grain centres, radii and velocities, and the grains feel the cells' pressure
// force [6.7] (held between updates), the drag [6.5] and the viscous moment [6.6] (both from the
// current velocities, every step), through Engine3D's external-load hook.
//
// Pressure models: liquid.model = kThesis ([6.1]–[6.3]) or kVolumeConstancy (plus the bulk
// response −K ΔV/V_ref of each interior cell, and with liquid.global_bulk_modulus the
// billet-wide −K_g (L − L0)/L0 in every liquid cell; models.md section 7). The cells get the
// time elapsed since their last update and integrate [6.1]–[6.3] per unit time
// (LiquidParameters::pressure_time); per step (pressure_time = 0) with update_interval > 1 it is
// set to the DEM step, so each update counts as update_interval of the thesis's steps.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem_service/engine3d/engine3d.h"
#include "dem_service/liquid/cells/cell_liquid_velocity.h"
#include "dem_service/liquid/cells/liquid_cells_3d.h"
#include "dem_service/liquid/cells/liquid_parameters.h"

namespace mushy::dem3d {

struct Billet3DParams {
  // Grains and contacts (count, solid_fraction, density, laws, friction, time step, mass
  // scaling, packing). liquid must stay kNone: the billet applies the liquid itself.
  Engine3DParams engine;
  dem::liquid::LiquidParameters liquid;  // model, bulk_modulus, viscosity, criteria ...
  dem::liquid::LiquidCells3DOptions cells;

  double radius = 0.0;           // m, the billet cylinder (packing cavity)
  double height = 0.0;           // m
  double die_speed = 0.0;        // m/s, the upper die; the lower one stays at z = 0
  double final_reduction = 0.5;  // Δh/h at the end of upset()
  std::uint32_t increments = 10;
  std::uint32_t update_interval = 1;  // DEM steps per liquid-cell update (1: the thesis)
  bool viscous_moment = true;         // [6.6] M_f = −8π η r³ ω
  // The drag [6.5] on the velocity relative to the liquid moving with the liquid cells
  // (liquid/cells/cell_liquid_velocity.h), else to a liquid at rest (the thesis as written). The
  // contract's default (liquid.flow = auto) is the cells'; the C++ default stays at rest.
  bool liquid_follows_cells = false;
  // After the side wall goes: DEM steps with the dies fixed, velocities zeroed every
  // engine.quench_interval steps, so the packing's stored elastic energy is spent before the
  // cells take their reference volumes (the thesis states no such step; 0 = none).
  std::uint64_t settle_steps = 1000;

  // Throws std::invalid_argument naming the member and what is allowed.
  void validate() const;
};

// The thesis's chapter-6 case (models.md section 8): 357 spheres at 57 %, μ = 0.1, K_n = 65
// MN/mm, K_t = 15 MN/mm, ρ_s = 0.00786 g/mm³, ρ_ℓ = 0.0069 g/mm³, η = 8 mPa s, to 50 %. Our
// choices where the thesis is silent (models.md section 9), documented here: a cylinder of
// radius 2 mm and height 4 mm (h/d = 1; the grain radius follows, 0.27 mm), die friction 0.25,
// damping ratios 0.3, mass scaling 1e8, time safety 0.3, die speed 0.1 m/s (quasi-static
// under the mass scaling: far below the contact wave speed), 10 increments, bulk modulus
// 10 GPa for kVolumeConstancy (a liquid metal's order of magnitude) and a billet-wide bulk
// modulus of 1e13 Pa. Why so stiff: under the mass scaling the grains' stresses are inertial,
// ρ (γ̇ d / I)² ~ 1e10 Pa (ρ = 7.9e11 kg/m³ scaled, γ̇ ≈ 40 /s, d = 0.54 mm, inertial number
// I ~ 0.1), and the liquid must hold the dilatancy against them: −40 GPa of suction then costs
// 0.4 % of the liquid (1e12: 3.5 %, bench/billet3d_bench.cc), while its spring (below
// bulk_stiffness_bound()) stays a fraction of the contacts'.
Billet3DParams thesis_billet_3d(dem::liquid::PressureModel model, std::uint32_t count = 357,
                                double solid_fraction = 0.57);

// One record: the state at the end of an increment (the cells as of their last update).
struct BilletRecord3D {
  double reduction = 0.0;                              // (h0 − h)/h0 of the die gap
  double gap = 0.0;                                    // m
  std::uint64_t steps = 0, updates = 0, rebuilds = 0;  // in this increment
  std::uint64_t flips = 0, relocated = 0;              // in this increment: the kept cells' repairs
  std::size_t cells = 0, liquid_cells = 0, interior = 0, free_surface = 0, removed = 0;
  double hull_volume = 0.0;    // m³, Σ all cells (the centres' convex hull)
  double billet_volume = 0.0;  // m³, Σ liquid (active) cells
  double liquid_volume = 0.0;  // m³, Σ liquid in the active cells
  // The billet's own volume: the grains still in it (in some liquid cell) plus the liquid of
  // its cells. Unlike billet_volume it does not change when a grain's share inside the
  // centres' hull does (a grain on the outside is half in the cells, one inside is whole).
  double grain_volume = 0.0;      // m³, Σ 4/3 π r³ of the grains not detached
  double material_volume = 0.0;   // m³, grain_volume + liquid_volume
  double global_pressure = 0.0;   // Pa, the billet-wide bulk term in every active cell
  std::size_t cavitated = 0;      // active cells held at −cavitation_pressure
  double reference_volume = 0.0;  // m³, Σ V_ref of the active cells (volume constancy)
  double interior_volume = 0.0;   // m³, Σ interior cells (the free-surface layer left out)
  double mean_pressure = 0.0;     // Pa, volume-weighted over the interior cells (gauge)
  double min_pressure = 0.0, max_pressure = 0.0;
  std::size_t detached = 0;  // grains in no liquid cell: scattered off the billet
  double die_force = 0.0;    // N, mean normal force on the upper die over the increment
  double max_overlap = 0.0;  // fraction of the radius
  double max_speed = 0.0;    // m/s, fastest grain at the end
  // Wall time of the increment (s): the cells' triangulation (move / relocate / rebuild),
  // pressure (cell shapes, degeneracy, free surface, [6.1]–[6.3], [6.7]), coupling (copying
  // the state in and the loads out, [6.5], [6.6]) and the rest (contacts, integration, ...).
  double triangulation_seconds = 0.0, pressure_seconds = 0.0, coupling_seconds = 0.0,
         rest_seconds = 0.0, total_seconds = 0.0;
};

class Billet3D {
 public:
  explicit Billet3D(const Billet3DParams& params);
  Billet3D(const Billet3D&) = delete;  // the engine's hook points at this object
  Billet3D& operator=(const Billet3D&) = delete;

  // Packs, removes the side wall (dies stay at 0 and height), builds the cells; returns the
  // packing's result and records the initial state (reduction 0) as history().front().
  PackingResult3D pack(const ProgressFn& progress = {});
  // As pack() from grains already packed in this cylinder (e.g. another engine's
  // pack_cylinder(), to compare billets that differ only after the packing): placed at rest
  // with this billet's time step, then the side removed, settled and the cells built.
  void pack_from(const Particles3D& packed);
  // One increment: the upper die to this reduction at die_speed. Needs pack() first.
  const BilletRecord3D& advance_to(double reduction);
  // All increments to final_reduction.
  const std::vector<BilletRecord3D>& upset(const ProgressFn& progress = {});

  const std::vector<BilletRecord3D>& history() const { return history_; }
  const SphereEngine& engine() const { return engine_; }
  SphereEngine& engine() { return engine_; }
  // The liquid cells; built by pack().
  const dem::liquid::LiquidCells3D& cells() const {
    if (!cells_) throw std::logic_error("billet3d: the liquid cells are built by pack()");
    return *cells_;
  }
  const Billet3DParams& params() const { return params_; }
  // liquid_follows_cells: the liquid's velocity at each grain at the last step; else empty.
  const std::vector<dem::liquid::Vec3>& cell_liquid_velocity() const {
    return cell_flow_.velocity();
  }
  // The bulk response's spring per grain, bounded above (N/m): 0 for the thesis model. The
  // per-cell term, plus (once pack() has taken the billet's liquid L0) the billet-wide one.
  double bulk_stiffness_bound() const;

  // The checkpoint, between increments: the engine's section "engine3d", then "billet3d" (the
  // liquid keys, the liquid cells with their kept tetrahedralisation and pressure history, the
  // [6.7] force held between updates, the update schedule, this increment's counters). A billet
  // restored from it (packed or not) continues bit-identically; history() is not part of it.
  // read_state() leaves the billet as it was when it throws.
  void write_state(dem::StateWriter& w) const;
  void read_state(const dem::StateFile& file);
  // The same as the bytes of a state file, for a restore in memory.
  std::string save() const;
  void restore(const std::string& bytes);

 private:
  dem::StateParameters cell_parameters() const;
  void start_billet();  // pack()'s steps after the packing
  double liquid_load(Particles3D& p, double dt);
  const std::vector<dem::liquid::Vec3>& cell_velocity(const Particles3D& p);
  void update_cells(const Particles3D& p, double dt);
  BilletRecord3D record(const IncrementStats3D* stats, double seconds) const;

  Billet3DParams params_;
  SphereEngine engine_;
  std::optional<dem::liquid::LiquidCells3D> cells_;  // after pack()
  std::vector<BilletRecord3D> history_;
  bool packed_ = false;
  std::uint64_t since_update_ = 0;
  double elapsed_ = 0.0;  // s since the last cell update
  std::vector<double> xyz_, vxyz_;
  std::vector<Vec3> pressure_force_;  // [6.7] of the last update, held between updates
  // liquid_follows_cells: the cells' liquid velocity at the grains, from the last update's
  // cells and this step's grains.
  dem::liquid::CellLiquidVelocity<dem::liquid::Vec3, 4> cell_flow_;
  std::vector<dem::liquid::Vec3> centres_, velocities_;
  // This increment's counters.
  std::uint64_t updates_ = 0, rebuilds_ = 0, flips_ = 0, relocated_ = 0;
  double triangulation_s_ = 0.0, pressure_s_ = 0.0, hook_s_ = 0.0;
};

}  // namespace mushy::dem3d
