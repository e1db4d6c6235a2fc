#pragma once
// Parameters of the liquid-pressure cell model (models.md section 6). SI units. Every choice the
// thesis leaves open is a member here with its documented default; validate() refuses values
// outside their range with a message naming the member and what is allowed.

#include <limits>

namespace mushy::dem::liquid {

// Which cells are "outside": both remove the degenerate cells first (angle / height-ratio
// criteria), then flood-fill from the infinite cell through removed cells.
enum class FreeSurfaceMethod {
  // The thesis: only the degeneracy criteria remove cells.
  kDegenerateFloodFill,
  // Additionally remove cells whose circumradius exceeds alpha (the interior of the alpha
  // complex, CGAL's REGULARIZED alpha shape with alpha = radius²): catches concave bays whose
  // spanning triangles are not degenerate.
  kAlphaShape,
};

// models.md [5.2]/[6.2] reads "P''_m = Σ L_k P'_k / Σ L_k + P_m", and P_m has two meanings in
// the scan. Both readings are offered; both keep a uniform pressure uniform.
enum class ExchangeOrder {
  // The flow increments [5.1] are added to last step's pressure, then the cells exchange
  // ("+P_m" read as the relaxation form P_m + Σ L_k (P'_k − P_m) / Σ L_k). Default.
  kAddThenExchange,
  // Last step's pressures exchange, then this step's increment is added ("+P_m" read as the
  // increment of this step).
  kExchangeThenAdd,
};

enum class PressureModel {
  kThesis,  // [5.1–5.3, 6.1–6.3] only
  // Plus a bulk response of each cell to its liquid-volume change: P += −K (V − V_ref)/V_ref.
  kVolumeConstancy,
};

// How a cell made by a topology change (flip, relocation, rebuild) gets its reference liquid
// volume V_ref (volume constancy; models.md section 7).
enum class ReferenceCarry {
  // The mean volumetric strain of its vertex grains' previous cells: local, but each new cell
  // forgives part of the strain of the cells it replaces, so the total reference drifts with
  // the liquid when cells are remade often (our first version).
  kGrainStrain,
  // The reference of the cells that vanished (or left the liquid) is handed to the new liquid
  // cells in proportion to their liquid volume: Σ V_ref over the liquid cells is conserved
  // across topology changes (the floor min_reference_fraction aside). Default.
  kConserveTotal,
};

struct LiquidParameters {
  double viscosity = 8.0e-3;    // η, Pa s (models.md section 8: 8 mPa s)
  double density = 6900.0;      // ρ_ℓ, kg/m³ (0.0069 g/mm³)
  double reynolds_limit = 1.0;  // 2D [5.1]/[5.5] logarithm frozen past this Re (see oseen_drag.h)

  double min_angle_deg = 10.0;     // triangles with an angle below this are degenerate
  double max_angle_deg = 170.0;    // ... or above this
  double height_ratio_min = 0.1;   // tetrahedra: height / regular height below this ...
  double height_ratio_max = 10.0;  // ... or above this are degenerate

  FreeSurfaceMethod free_surface = FreeSurfaceMethod::kDegenerateFloodFill;
  double alpha_radius_factor = 2.0;  // alpha radius = factor × mean grain radius

  double atmospheric_pressure = 0.0;  // Pa, gauge; free-surface cells hold it
  ExchangeOrder exchange_order = ExchangeOrder::kAddThenExchange;
  int exchange_sweeps = 1;  // Jacobi sweeps of [5.2] per update (thesis: 1)
  // How the [5.1]/[6.1] increments and the [5.2]/[6.2] exchange are integrated in time
  // (liquid.pressure_time). > 0 (s): per unit time, as the rate dP/dt = (Φ(P) − P) / t_ref with
  // Φ the thesis's per-step update (increment and exchange): an update over dt moves the
  // pressures dt / t_ref of the way to Φ(P), in ceil(dt / t_ref) equal sub-steps if dt > t_ref.
  // The pressures then do not depend on the DEM step; t_ref is the step at which the thesis's
  // per-step reading gives the same result. 0: the thesis's literal reading, Φ applied once per
  // update whatever dt (the pressures depend on the time step). Default 10 µs: the billet
  // cases' DEM step at time.safety 0.3 under mass scaling 1e8 (docs/dem_engine.md).
  double pressure_time = 1.0e-5;

  PressureModel model = PressureModel::kThesis;
  double bulk_modulus = 0.0;  // K, Pa; must be > 0 with kVolumeConstancy
  // The reference liquid volume of a cell is at least this fraction of the cell: it bounds the
  // bulk stiffness a grain feels at about K · thickness / (2 · fraction) in 2D (a full cell
  // would otherwise be infinitely stiff and blow the time step up).
  double min_reference_fraction = 0.05;
  ReferenceCarry reference_carry = ReferenceCarry::kConserveTotal;
  // Volume constancy: the free-surface cells feel the bulk term too (their flow pressure stays
  // atmospheric). false: they are held at atmospheric pressure entirely (the thesis's rule).
  bool bulk_on_free_surface = false;
  // Volume constancy (ignored by kThesis), billet-wide: one more pressure, −K_g (L − L0)/L0, added
  // to every active (interior and free-surface) cell, L the liquid of all active cells and L0 its
  // value at the first update (after construction or reset()). It does not depend on the cells'
  // identities, so no re-triangulation forgives any growth, and a uniform pressure loads only the
  // grains on the billet's outside (its resultant on a closed shell of cells is zero): an undrained
  // billet whose liquid is conserved. 0: off (the per-cell term alone). Pa, >= 0.
  double global_bulk_modulus = 0.0;
  // Cavitation: the total (gauge) pressure of a cell is not below −cavitation_pressure (Pa, > 0;
  // infinity: no bound, the default, as a liquid held in the grains' pores by its films).
  double cavitation_pressure = std::numeric_limits<double>::infinity();

  // [6.5] F_f = −c π η r v: 4, Stokes's shear part, since the cells' F_p [6.7] carries the
  // pressure part (Stokes's 6 = 4 + 2 would count that part twice).
  double drag_coefficient_3d = 4.0;
  double thickness = 1.0;  // 2D: forces per unit length × this slice thickness (m)

  // Topology maintenance: false keeps the triangulation, moves its points and repairs it by
  // flips (rebuilding only when a cell inverts or the hull stops being convex); true rebuilds
  // from scratch every update (the thesis; for comparison).
  bool rebuild_every_step = false;

  // Throws std::invalid_argument naming the offending member and the allowed range.
  void validate() const;
};

}  // namespace mushy::dem::liquid
