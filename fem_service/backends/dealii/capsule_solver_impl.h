#pragma once
// The capsule solver's state and steps (private to the backend): included by the two deal.II
// translation units, capsule_solver.cc (set-up, the driver, remeshing, the public face) and
// capsule_assembly.cc (assembly of [2.7] and the measures integrated over the mesh). The plain
// geometry lives in deal.II-free files: cavity_constraint.h, die_contact.h, initial_mesh.h,
// remesh_step.h.
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <chrono>
#include <numbers>
#include <string>
#include <vector>

#include "fem_service/backends/dealii/capsule_solver.h"
#include "fem_service/backends/dealii/cavity_constraint.h"
#include "fem_service/backends/dealii/die_contact.h"
#include "fem_service/backends/dealii/initial_mesh.h"

namespace mushy::fem::capsule {

using dealii::types::global_dof_index;

namespace internal {

constexpr unsigned kQ = 4;  // quadrature points per cell (2 x 2 Gauss)

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct SnapshotData final : CapsuleSolver::Snapshot {
  MeshTopology mesh;
  std::vector<char> on_axis, on_interface, on_boundary, reported;
  std::vector<int> contact;
  std::vector<unsigned> chain;
  std::vector<double> strain, velocity, node_k, node_normal, node_area;
  double lambda = 0.0, reduction = 0.0, time = 0.0, cavity_volume0 = 0.0;
  unsigned steps = 0, generation = 0;
  double quality_ref = 1.0, angle_ref = 0.0;
};

}  // namespace internal
using internal::SnapshotData;

class CapsuleSolver::Impl {
 public:
  explicit Impl(const Parameters& p);

  IncrementReport advance_to(double target, const internal::CavityLoad& load);

  // ---- state
  Parameters prm;
  internal::DieGeometry dies;
  bool axisymmetric = false;
  double sym = 1.0;  // whole body / modelled half (plane strain 2, axisymmetric 1)
  double weight_thickness = 1.0;
  dealii::Triangulation<2> tria;
  dealii::FESystem<2> fe{dealii::FE_Q<2>(1), 2};
  dealii::DoFHandler<2> dof;
  dealii::QGauss<2> quadrature{2};
  internal::MeshTopology topology;  // cells; vertex positions live in tria
  std::vector<std::array<global_dof_index, 2>> vdofs;
  std::vector<char> on_axis, on_interface, on_boundary;
  std::vector<std::array<unsigned, 2>> boundary_edges;  // in deal.II's cell and face order
  std::vector<char> reported;  // interface nodes given to the DEM (not remeshing's midpoints)
  std::vector<int> contact;
  std::vector<unsigned> chain;  // cavity wall, counter-clockwise, from the axis to the axis
  std::vector<double> strain;   // effective strain per quadrature point
  std::vector<double> rate;     // effective strain rate per quadrature point (last solve)
  std::vector<std::array<double, 4>> cell_stress;  // mean stress per cell (last solve)
  std::vector<double> node_k, node_normal, node_area, node_friction;
  dealii::Vector<double> v;
  double lam = 0.0;
  double red = 0.0, t = 0.0, cavity_volume0 = 0.0;
  unsigned steps = 0;
  unsigned generation = 0;  // remeshes so far
  // Mesh quality and smallest corner angle right after the last remesh (or of the initial mesh).
  double quality_ref = 1.0, angle_ref = 0.0;
  double last_strain_transfer = 0.0;  // relative change of the strain integral at the last remesh
  bool fresh_mesh = false;            // just remeshed: the next solve starts with direct iterations

  dealii::SparsityPattern sparsity;
  dealii::SparseMatrix<double> matrix;
  dealii::AffineConstraints<double> constraints, zero_constraints;
  dealii::Vector<double> residual, residual_full, grad_g, grad_g_full;
  dealii::Vector<double> cavity_force_full;  // the segment pressures' part of residual_full
  double g_value = 0.0;
  double plastic_power = 0.0, friction_power = 0.0;
  double assembly_seconds = 0.0, solve_seconds = 0.0;
  unsigned newton_iterations = 0;

  bool has_cavity() const { return !chain.empty(); }
  // Volume per unit area of the modelled section at radius r: 2 pi r, or the slice's thickness.
  double section_weight(double r) const {
    return axisymmetric ? 2 * std::numbers::pi * r : weight_thickness;
  }
  // sym * the integral over the capsule of f(cell index, quadrature point).
  template <class F>
  double integrate(F f) const;
  double die_y(int die, double x) const { return dies.y(die, x, red); }

  // ---- set-up (capsule_solver.cc)
  void set_initial_state();  // the structured mesh and its contacts, no strain
  void rebuild(const internal::MeshTopology& mesh);
  void set_vertex_positions(const std::vector<Vec2>& x);
  std::vector<Vec2> vertex_positions() const;
  void find_boundary();
  void setup_constraints();
  void initial_guess();
  void compute_contact_areas();

  // ---- assembly (capsule_assembly.cc)
  enum class Mode { kNewton, kSecant, kResidual };
  void assemble(double dt, const internal::CavityLoad& load, Mode mode);
  template <class Cell, class Scratch>
  void assemble_cell(const Cell& cell, Scratch& scratch, Mode mode, std::vector<double>& node_sigma,
                     std::vector<double>& node_volume);
  void assemble_friction(Mode mode);
  void assemble_cavity(double dt, const internal::CavityLoad& load, bool want_matrix);
  void assemble_segment_deviations(double dt, const std::vector<double>& deviation,
                                   bool want_matrix);

  // ---- the step (capsule_solver.cc)
  bool solve_newton(double dt, const internal::CavityLoad& load, bool first_guess,
                    std::string& why);
  bool solve_bordered(bool constrained, dealii::Vector<double>& dv, double& dlam, std::string& why);
  bool solve_with_contact(double dt, const internal::CavityLoad& load, bool first_guess,
                          std::string& why, IncrementReport& report);
  void record_power_balance(const internal::CavityLoad& load, IncrementReport& report) const;
  bool try_step(double dr, const internal::CavityLoad& load, bool first_guess, std::string& why,
                IncrementReport& report);
  void move_mesh(double dt);
  unsigned detect_new_contacts();
  void remesh_if_needed(IncrementReport& report);
  void check_mesh_quality() const;  // std::runtime_error below fem.min_mesh_quality
  [[noreturn]] void throw_step_failure(const std::string& why) const;
  void finish_report(const internal::CavityLoad& load, IncrementReport& report) const;

  // ---- remeshing (capsule_solver.cc; the node bookkeeping in remesh_step.h)
  bool needs_remesh() const;
  double remesh();
  void transfer_fields(const internal::MeshTopology& old, const std::vector<double>& old_vx,
                       const std::vector<double>& old_vy, const std::vector<int>& from);

  // ---- measures over the mesh (capsule_assembly.cc)
  double capsule_volume() const;
  double strain_integral() const;  // of the effective strain (m^3)
  double mesh_quality() const;
  double min_corner_angle() const;
  double cavity_wall_normal_stress() const;
  std::vector<Vec2> quadrature_points() const;
  // ---- measures on the nodes (capsule_solver.cc)
  std::vector<Vec2> chain_points(double dt) const;  // the cavity wall at x + v dt
  double magnet_volume() const;
  double die_load() const;
  // Reported interface nodes in the chain, and the interface's segments (whole width).
  std::vector<Vec2> reported_points() const;
  std::size_t interface_segments() const;

  SnapshotData save() const;
  void restore(const SnapshotData& s);
};

}  // namespace mushy::fem::capsule
