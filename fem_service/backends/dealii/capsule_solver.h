#pragma once
// The rigid-viscoplastic capsule FEM [2.7] on deal.II: slightly compressible Osakada-Mori
// material, bilinear quads with a mean-dilatation (B-bar) volumetric strain rate, plane strain or
// axisymmetric, node-on-die contact with friction, one global Lagrange multiplier holding the
// magnet cavity's volume (or a prescribed cavity pressure), Newton-Raphson with line search, and
// updated-Lagrangian steps that are cut and retried when Newton fails.
//
// Only the right half (x >= 0) is modelled: x = 0 is the symmetry plane (plane strain) or the
// axis (axisymmetric); both take v_x = 0. Reported totals (load, volumes) are for the whole body.
// The lower die face passes through y = 0 on the axis; the upper die moves down at the die
// speed. "Reduction" is that of the capsule's height (die stroke / initial capsule height).
//
// No deal.II header leaks out of this file: the implementation lives in capsule_solver.cc (set-up,
// driver, remeshing) and capsule_assembly.cc (assembly, measures), on capsule_solver_impl.h.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fem_service/backends/dealii/parameters.h"
#include "support/vec2.h"

namespace mushy::fem::capsule {

// What one call of advance_to() did and where it ended. Powers are W for the whole body.
struct IncrementReport {
  double reduction = 0.0;
  double time = 0.0;
  double die_load = 0.0;         // N, compression positive
  double magnet_pressure = 0.0;  // Pa, compression positive (-lambda); 0 without a cavity
  double magnet_volume = 0.0;    // m^3 (plane strain: area x thickness)
  double capsule_volume = 0.0;   // m^3 of the capsule material
  double mesh_quality = 1.0;     // worst cell's min/mean Jacobian at its Gauss points
  double die_power = 0.0;        // load x die speed
  double plastic_power = 0.0;    // int sigma : eps_dot dV
  double friction_power = 0.0;   // sum tau |dv| dS
  double magnet_power = 0.0;     // pressure x cavity volume rate
  unsigned steps = 0;            // updated-Lagrangian steps taken
  unsigned newton_iterations = 0;
  unsigned cuts = 0;                  // steps halved after a failure
  unsigned contact_changes = 0;       // nodes that touched or left a die
  unsigned remeshes = 0;              // remeshes during this call
  double remesh_volume_change = 0.0;  // largest relative capsule/magnet volume change of a remesh
  double assembly_seconds = 0.0;
  double solve_seconds = 0.0;
};

// Caps deal.II's worker threads for the whole process (MultithreadInfo::set_thread_limit; 0:
// deal.II's default, all cores or DEAL_II_NUM_THREADS). The solver's results depend on that
// count in their last bits, so a fixed count is what makes a re-run bit-identical anywhere.
void set_thread_limit(unsigned threads);
unsigned thread_count();  // the worker threads deal.II uses now

class CapsuleSolver {
 public:
  // Validates the parameters (std::invalid_argument) and builds the initial mesh.
  explicit CapsuleSolver(const Parameters& parameters);
  ~CapsuleSolver();
  CapsuleSolver(const CapsuleSolver&) = delete;
  CapsuleSolver& operator=(const CapsuleSolver&) = delete;

  // Upsets the capsule to `reduction` in steps of at most newton.max_reduction_step. With a
  // prescribed pressure (Pa, compression positive) the cavity takes that pressure instead of the
  // volume constraint. std::runtime_error when a step still fails after newton.max_cuts cuts;
  // the solver is then left at the start of the failing step.
  IncrementReport advance_to(double reduction, std::optional<double> prescribed_pressure = {});
  // The same with a pressure per interface segment instead of the volume constraint (two-way
  // coupling per segment): Pa, compression positive, in the order of interface_polygon()'s
  // segments (node k to node k + 1; plane strain, the last back to node 0). The wall under each
  // segment carries the normal traction -p n (n out of the capsule); in plane strain the
  // segments of the mirrored half act through their mean with the modelled one (the model is
  // symmetric), in axisymmetry each meridian segment's pressure acts as given. The report's
  // magnet_pressure is the length- (axisymmetric: area-) weighted mean on the interface at the
  // start of the call. std::invalid_argument when the count is not interface_segments() or a
  // value is not finite.
  IncrementReport advance_with_segment_pressures(double reduction,
                                                 const std::vector<double>& segment_pressure);

  double reduction() const;
  double time() const;
  double upper_die_height() const;  // y of the upper die face on the axis
  double lower_die_height() const;  // y of the lower die face on the axis (0 unless concave)

  // The magnet cavity: plane strain, a closed counter-clockwise polygon over the whole width
  // (the modelled half mirrored); axisymmetric, the meridian profile (the modelled half, from the
  // axis at the bottom to the axis at the top, open). Same node count for the whole run. Empty
  // without a cavity.
  std::vector<Vec2> interface_polygon() const;
  // Plane strain interface_polygon().size(), axisymmetric one less.
  std::size_t interface_segments() const;
  double magnet_volume() const;
  double capsule_volume() const;
  double mesh_quality() const;
  // Mean normal stress (tension positive) of the capsule on the cavity wall, from the element
  // stresses: the independent check of the multiplier (lambda).
  double cavity_wall_normal_stress() const;
  // Lagrange multiplier of the volume constraint (Pa): the magnet's mean stress.
  double lambda() const;

  // The mesh of the modelled half with cell means of the fields, for output. Cells are listed
  // counter-clockwise (not in deal.II's order).
  struct MeshFields {
    std::vector<Vec2> vertices;
    std::vector<std::array<unsigned, 4>> cells;
    std::vector<double> effective_strain, strain_rate, flow_stress, mean_stress;
    unsigned generation = 0;  // remeshes so far
  };
  MeshFields mesh_fields() const;
  unsigned remeshes() const;
  double min_corner_angle() const;  // rad, over all cells
  // Integral of the effective strain over the capsule (m^3): what a transfer should keep.
  double strain_integral() const;
  // Remesh now (tests; advance_to remeshes by itself on the fem.remesh_* criteria). Returns the
  // largest relative change of the capsule and magnet volumes.
  double remesh();
  // Relative change of strain_integral() across the last remesh (the transfer's smoothing).
  double last_strain_transfer() const;

  // Geometry probes for the tests: outer boundary nodes (x >= 0) and the mean effective strain.
  std::vector<Vec2> outer_boundary() const;
  double max_outer_x() const;
  double min_inner_x() const;  // smallest x of the through-hole's surface (ring)
  double mean_effective_strain() const;
  std::size_t n_cells() const;
  std::size_t n_dofs() const;

  // The whole state needed to redo a step (implicit coupling).
  struct Snapshot {
    virtual ~Snapshot();
  };
  std::unique_ptr<Snapshot> save() const;
  void restore(const Snapshot& snapshot);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mushy::fem::capsule
