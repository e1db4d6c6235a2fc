// The capsule FEM: set-up, the driver, remeshing and the public face. The assembly of the
// functional lives in capsule_assembly.cc; the plain geometry of the three concerns in
// cavity_constraint.h (the magnet's volume multiplier and segment pressures), die_contact.h
// (contact detection, release and friction) and remesh_step.h (a new mesh and the nodes' roles).
//
// The driver reads as the algorithm (advance_to):
//   while the target reduction is not reached:
//     save the state; try_step(dr) = { the die faces each contact node stands for; solve with
//     contact (set up die constraints; Newton: direct iterations for the first guess, then
//     Newton-Raphson with line search on the functional [2.7]; release nodes whose die force
//     turned tensile and re-solve); record the power balance; move the mesh (integrating the
//     effective strain); put nodes that reached a die into contact };
//     remesh if the mesh has degraded; stop if it is still too poor;
//     on failure restore and halve dr, at most newton.max_cuts times in a row.
//
// The functional of [2.7] for the velocities v of the modelled half, at the configuration x:
//   Phi(v) = int E(eps_dot(v)) dV + sum_i F_i U(s_i) + mu G(v),   E = sigma eps_dot / (1 + m)
// with s_i the slip of contact node i, U the arctan-regularised |s|, and
//   G(v) = (V_m(x + v dt) - V_m0) / dt
// the cavity's volume rate measured at the end of the step, so that holding G = 0 keeps the
// magnet's volume exactly (no drift to correct afterwards). mu = lambda, the unknown multiplier,
// or mu = -p for a prescribed cavity pressure p (two-way coupling). With a pressure p_e per
// cavity wall edge e, the work of the tractions -p_e n is sum_e -p_e S_e(v) / dt, S_e the volume
// edge e sweeps into the cavity over the step; sum_e S_e = V_m(x + v dt) - V_m(x), so this is
// -p G + sum_e -(p_e - p) S_e / dt up to a constant: the mean p goes through G like a uniform
// pressure, and only the deviations through the edges (equal p_e are then exactly the uniform
// case, and the edges' large telescoping terms cancel to the deviations' round-off only).
#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "fem_service/backends/dealii/capsule_solver_impl.h"
#include "fem_service/backends/dealii/field_transfer.h"
#include "fem_service/backends/dealii/remesh_step.h"

namespace mushy::fem::capsule {

namespace internal {
// A converged velocity above this many die speeds is taken as a spurious root (upsetting moves
// material at a few die speeds at most).
constexpr double kRunawayFactor = 30.0;

const Parameters& validated(const Parameters& p) {
  p.validate();
  return p;
}
}  // namespace internal

CapsuleSolver::Snapshot::~Snapshot() = default;

// ------------------------------------------------------------------------------ set-up

CapsuleSolver::Impl::Impl(const Parameters& p) : prm(internal::validated(p)), dies(prm) {
  axisymmetric = prm.geometry.dimension == Dimension::kAxisymmetric;
  sym = axisymmetric ? 1.0 : 2.0;
  weight_thickness = prm.geometry.thickness;
  set_initial_state();
  initial_guess();
  quality_ref = mesh_quality();
  angle_ref = min_corner_angle();
}

// The structured mesh of the right half (initial_mesh.h), the nodes on a die face in contact,
// no strain yet, and the friction stress of the first iteration at the nominal strain rate.
void CapsuleSolver::Impl::set_initial_state() {
  const auto& g = prm.geometry;
  const internal::InitialMesh initial = internal::make_initial_mesh(g, prm.mesh.element_size);
  const std::size_t nv = initial.mesh.vertices.size();
  on_axis = initial.on_axis;
  on_interface = initial.on_interface;
  chain = initial.chain;
  reported = on_interface;  // all of the wall's nodes at first
  rebuild(initial.mesh);
  strain.assign(initial.mesh.cells.size() * internal::kQ, 0.0);
  rate.assign(strain.size(), 0.0);
  cell_stress.assign(initial.mesh.cells.size(), {0, 0, 0, 0});
  contact =
      internal::initial_contacts(initial.mesh.vertices, on_boundary, on_interface, dies, g.height);
  const double nominal_rate = prm.dies.speed / g.height;
  node_k.assign(nv, flow_stress(prm.material, 0.0, nominal_rate) / std::sqrt(3.0));
  node_normal.assign(nv, 0.0);
  node_area.assign(nv, 0.0);
  node_friction.assign(nv, 0.0);
  cavity_volume0 =
      has_cavity()
          ? internal::cavity_volume(chain_points(0.0), axisymmetric, weight_thickness).volume
          : 0.0;
}

void CapsuleSolver::Impl::rebuild(const internal::MeshTopology& mesh) {
  std::vector<dealii::Point<2>> points;
  points.reserve(mesh.vertices.size());
  for (const Vec2 x : mesh.vertices) points.emplace_back(x.x, x.y);
  std::vector<dealii::CellData<2>> cells(mesh.cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c)
    for (unsigned k = 0; k < 4; ++k) cells[c].vertices[k] = mesh.cells[c][k];
  dof.clear();
  tria.clear();
  tria.create_triangulation(points, cells, dealii::SubCellData());
  // The strain history is indexed by cell: the triangulation must keep our cell order.
  topology.cells.resize(cells.size());
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned k = 0; k < 4; ++k) {
      if (cell->vertex_index(k) != cells[cell->active_cell_index()].vertices[k])
        throw std::logic_error("capsule mesh: deal.II reordered the cells or their vertices");
      topology.cells[cell->active_cell_index()][k] = cell->vertex_index(k);
    }
  // Every cell positively oriented in deal.II's vertex order (a reflected cell would make its
  // Jacobian, and so its stiffness, negative).
  for (const auto& c : topology.cells) {
    const Vec2 a = mesh.vertices[c[0]], b = mesh.vertices[c[1]], d = mesh.vertices[c[2]],
               e = mesh.vertices[c[3]];
    if (!(cross(e - a, d - b) > 0.0))
      throw std::logic_error("capsule mesh: a cell is not positively oriented");
  }
  topology.vertices.clear();
  dof.reinit(tria);
  dof.distribute_dofs(fe);
  vdofs.assign(mesh.vertices.size(), {0, 0});
  for (const auto& cell : dof.active_cell_iterators())
    for (unsigned k = 0; k < 4; ++k)
      for (unsigned c = 0; c < 2; ++c)
        vdofs[cell->vertex_index(k)][c] = cell->vertex_dof_index(k, c);
  dealii::DynamicSparsityPattern dsp(dof.n_dofs());
  dealii::DoFTools::make_sparsity_pattern(dof, dsp);
  sparsity.copy_from(dsp);
  matrix.reinit(sparsity);
  v.reinit(dof.n_dofs());
  residual.reinit(dof.n_dofs());
  residual_full.reinit(dof.n_dofs());
  grad_g.reinit(dof.n_dofs());
  grad_g_full.reinit(dof.n_dofs());
  cavity_force_full.reinit(dof.n_dofs());
  find_boundary();
}

// The boundary's edges in deal.II's cell and face order (what contact areas and the remesher's
// loop walk), and the nodes on them.
void CapsuleSolver::Impl::find_boundary() {
  on_boundary.assign(tria.n_vertices(), 0);
  boundary_edges.clear();
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < 4; ++f)
      if (cell->face(f)->at_boundary()) {
        const unsigned i = cell->face(f)->vertex_index(0), j = cell->face(f)->vertex_index(1);
        boundary_edges.push_back({i, j});
        on_boundary[i] = on_boundary[j] = 1;
      }
}

std::vector<Vec2> CapsuleSolver::Impl::vertex_positions() const {
  std::vector<Vec2> x;
  x.reserve(tria.n_vertices());
  for (const dealii::Point<2>& p : tria.get_vertices()) x.push_back({p[0], p[1]});
  return x;
}

void CapsuleSolver::Impl::set_vertex_positions(const std::vector<Vec2>& x) {
  std::vector<char> done(tria.n_vertices(), 0);
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned k = 0; k < 4; ++k) {
      const unsigned i = cell->vertex_index(k);
      if (done[i]) continue;
      done[i] = 1;
      cell->vertex(k) = dealii::Point<2>(x[i].x, x[i].y);
    }
}

// v_x = 0 on the axis / symmetry plane; a node on a die keeps the die's normal velocity,
// n . v = n . v_die, i.e. v_y = (n . v_die - n_x v_x) / n_y. zero_constraints are the same
// lines without inhomogeneity: what Newton corrections obey.
void CapsuleSolver::Impl::setup_constraints() {
  constraints.clear();
  zero_constraints.clear();
  for (std::size_t i = 0; i < vdofs.size(); ++i) {
    if (on_axis[i]) {
      constraints.add_line(vdofs[i][0]);
      zero_constraints.add_line(vdofs[i][0]);
    }
    if (contact[i] == internal::kNoDie) continue;
    const auto n = dies.normal(contact[i]);
    const auto vd = dies.velocity(contact[i]);
    const global_dof_index y = vdofs[i][1];
    constraints.add_line(y);
    zero_constraints.add_line(y);
    if (!on_axis[i] && std::abs(n[0]) > 1e-14) {
      constraints.add_entry(y, vdofs[i][0], -n[0] / n[1]);
      zero_constraints.add_entry(y, vdofs[i][0], -n[0] / n[1]);
    }
    constraints.set_inhomogeneity(y, (n[0] * vd[0] + n[1] * vd[1]) / n[1]);
  }
  constraints.close();
  zero_constraints.close();
}

// Homogeneous upsetting as the first guess: v_y = -V y / h, v_x = f V x / h (f = 1 plane
// strain, 1/2 axisymmetric).
void CapsuleSolver::Impl::initial_guess() {
  const double h = prm.geometry.height * (1.0 - red), V = prm.dies.speed;
  const double f = axisymmetric ? 0.5 : 1.0;
  const auto& x = tria.get_vertices();
  for (std::size_t i = 0; i < vdofs.size(); ++i) {
    v(vdofs[i][0]) = f * V * x[i][0] / h;
    v(vdofs[i][1]) = -V * x[i][1] / h;
  }
  setup_constraints();
  constraints.distribute(v);
}

void CapsuleSolver::Impl::compute_contact_areas() {
  internal::contact_areas(boundary_edges, vertex_positions(), contact, axisymmetric,
                          weight_thickness, node_area);
}

// ------------------------------------------------------------------------------ Newton

// Newton-Raphson on the bordered system [K c; c^T 0] [dv; dlambda] = -[R; G]. Converged when
// both the velocity correction and the force residual are small (and the cavity's volume is
// held).
bool CapsuleSolver::Impl::solve_newton(double dt, const internal::CavityLoad& load,
                                       bool first_guess, std::string& why) {
  const auto& np = prm.newton;
  const bool constrained = has_cavity() && !load.pressure;
  dealii::Vector<double> dv(dof.n_dofs()), v0;
  double dv_rel = 1.0;
  for (unsigned it = 0; it < np.max_iterations; ++it) {
    const bool secant = first_guess && it < np.direct_iterations;
    assemble(dt, load, secant ? Mode::kSecant : Mode::kNewton);
    const double rnorm = residual.l2_norm(), fnorm = residual_full.l2_norm();
    if (!std::isfinite(rnorm) || !std::isfinite(fnorm)) {
      why = "the residual is not finite";
      return false;
    }
    const bool volume_held =
        !constrained || std::abs(g_value) * dt <= 1e-11 * std::abs(cavity_volume0);
    if (it > 0 && !secant && dv_rel < np.velocity_tolerance &&
        rnorm <= np.force_tolerance * fnorm && volume_held) {
      // The cavity constraint measured at the end of the step is quadratic in v and has a
      // spurious root where the cavity folds over; a velocity far beyond the die speed is that.
      const double limit = internal::kRunawayFactor * prm.dies.speed;
      if (v.linfty_norm() > limit) {
        why = "the velocity ran away to " + std::to_string(v.linfty_norm() / prm.dies.speed) +
              " times the die speed (a spurious solution)";
        return false;
      }
      return true;
    }
    ++newton_iterations;
    double dlam = 0.0;
    if (!solve_bordered(constrained, dv, dlam, why)) return false;
    // Line search on the residual norm: halve the step while it does not decrease.
    v0 = v;
    const double lam0 = lam;
    double alpha = 1.0;
    for (int ls = 0; ls < 6; ++ls) {
      v = v0;
      v.add(alpha, dv);
      lam = lam0 + alpha * dlam;
      if (ls == 5 || secant) break;
      assemble(dt, load, Mode::kResidual);
      const double r_try = residual.l2_norm();
      if (std::isfinite(r_try) && r_try < (1.0 - 1e-4 * alpha) * rnorm) break;
      if (rnorm <= np.force_tolerance * fnorm) break;  // already at the noise floor
      alpha /= 2.0;
    }
    dv_rel = alpha * dv.l2_norm() / std::max(v.l2_norm(), 1e-300);
    why = "no convergence in " + std::to_string(np.max_iterations) +
          " iterations (|dv|/|v| = " + std::to_string(dv_rel) +
          ", |R|/|f| = " + std::to_string(rnorm / std::max(fnorm, 1e-300)) + ")";
  }
  return false;
}

// The Newton correction dv of the assembled system and, with the volume constraint, dlambda
// (else 0): two back-substitutions with one factorisation of K. False (and `why`) when the
// constraint is singular.
bool CapsuleSolver::Impl::solve_bordered(bool constrained, dealii::Vector<double>& dv, double& dlam,
                                         std::string& why) {
  const auto t0 = std::chrono::steady_clock::now();
  dealii::SparseDirectUMFPACK solver;
  dealii::Vector<double> a(dof.n_dofs());
  solver.initialize(matrix);
  a = residual;
  a *= -1.0;
  solver.solve(a);
  zero_constraints.distribute(a);
  dlam = 0.0;
  if (constrained) {
    dealii::Vector<double> bvec(grad_g);
    solver.solve(bvec);
    zero_constraints.distribute(bvec);
    const double cb = grad_g_full * bvec;
    if (!(std::abs(cb) > 0.0)) {
      why = "the volume constraint is singular";
      return false;
    }
    dlam = (grad_g_full * a + g_value) / cb;
    dv = a;
    dv.add(-dlam, bvec);
  } else {
    dv = a;
  }
  solve_seconds += internal::seconds_since(t0);
  return true;
}

// ------------------------------------------------------------------------------ a step

// Newton with the current contacts; nodes whose die force turned tensile leave the die and the
// step is solved again (at most 10 rounds).
bool CapsuleSolver::Impl::solve_with_contact(double dt, const internal::CavityLoad& load,
                                             bool first_guess, std::string& why,
                                             IncrementReport& report) {
  for (int round = 0;; ++round) {
    setup_constraints();
    constraints.distribute(v);
    if (!solve_newton(dt, load, first_guess || round > 0 || fresh_mesh, why)) return false;
    const unsigned released = internal::release_tensile_nodes(contact, node_normal);
    if (released == 0) return true;
    report.contact_changes += released;
    if (round == 10) {
      why = "contact did not settle (nodes keep leaving the die)";
      return false;
    }
    compute_contact_areas();
  }
}

// The converged step's balance of power: die = plastic + friction + magnet.
void CapsuleSolver::Impl::record_power_balance(const internal::CavityLoad& load,
                                               IncrementReport& report) const {
  const double mu = load.pressure ? -*load.pressure : lam;
  report.die_load = die_load();
  report.die_power = report.die_load * prm.dies.speed;
  report.plastic_power = sym * plastic_power;
  report.friction_power = sym * friction_power;
  report.magnet_power = has_cavity() ? sym * mu * (grad_g_full * v) : 0.0;
  if (has_cavity() && load.per_segment()) report.magnet_power += sym * (cavity_force_full * v);
  report.magnet_pressure = has_cavity() ? -mu : 0.0;
}

bool CapsuleSolver::Impl::try_step(double dr, const internal::CavityLoad& load, bool first_guess,
                                   std::string& why, IncrementReport& report) {
  const double dt = dr * prm.geometry.height / prm.dies.speed;
  compute_contact_areas();
  if (!solve_with_contact(dt, load, first_guess, why, report)) return false;
  record_power_balance(load, report);
  move_mesh(dt);
  red += dr;
  t += dt;
  report.contact_changes += detect_new_contacts();
  ++steps;
  fresh_mesh = false;
  return true;
}

// Updated Lagrangian: x += v dt; the effective strain integrates at the quadrature points.
void CapsuleSolver::Impl::move_mesh(double dt) {
  auto x = vertex_positions();
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i].x += dt * v(vdofs[i][0]);
    x[i].y += dt * v(vdofs[i][1]);
    if (on_axis[i]) x[i].x = 0.0;
  }
  set_vertex_positions(x);
  for (std::size_t k = 0; k < strain.size(); ++k) strain[k] += rate[k] * dt;
}

// A free boundary node that reached a die is put on it and constrained from the next step on.
unsigned CapsuleSolver::Impl::detect_new_contacts() {
  auto x = vertex_positions();
  const unsigned added =
      internal::detect_new_contacts(x, on_boundary, on_interface, contact, dies, red);
  if (added) set_vertex_positions(x);
  return added;
}

void CapsuleSolver::Impl::remesh_if_needed(IncrementReport& report) {
  if (!needs_remesh()) return;
  report.remesh_volume_change = std::max(report.remesh_volume_change, remesh());
  ++report.remeshes;
}

void CapsuleSolver::Impl::check_mesh_quality() const {
  const double q = mesh_quality();
  if (!(q < prm.mesh.min_quality)) return;
  std::ostringstream s;
  s << "mesh quality " << q << " fell below fem.min_mesh_quality (" << prm.mesh.min_quality
    << ") at " << 100 * red << " % reduction after " << generation << " remeshes"
    << (generation >= prm.remesh.max_remeshes && prm.remesh.max_remeshes > 0
            ? " (fem.max_remeshes reached)"
            : "");
  throw std::runtime_error(s.str());
}

void CapsuleSolver::Impl::throw_step_failure(const std::string& why) const {
  std::ostringstream s;
  s << "the capsule FEM failed at " << 100 * red << " % reduction after " << prm.newton.max_cuts
    << " cuts of the step (fem.max_cuts): " << why;
  throw std::runtime_error(s.str());
}

void CapsuleSolver::Impl::finish_report(const internal::CavityLoad& load,
                                        IncrementReport& report) const {
  report.reduction = red;
  report.time = t;
  report.magnet_volume = magnet_volume();
  report.capsule_volume = capsule_volume();
  report.mesh_quality = mesh_quality();
  report.newton_iterations = newton_iterations;
  report.assembly_seconds = assembly_seconds;
  report.solve_seconds = solve_seconds;
  if (has_cavity() && load.pressure) report.magnet_pressure = *load.pressure;
}

IncrementReport CapsuleSolver::Impl::advance_to(double target, const internal::CavityLoad& load) {
  IncrementReport report;
  assembly_seconds = solve_seconds = 0.0;
  newton_iterations = 0;
  if (!(target >= red - 1e-12) || !(target < 1.0))
    throw std::invalid_argument("capsule solver: target reduction " + std::to_string(target) +
                                " must be in [current reduction, 1)");
  unsigned cut = 0;
  while (red < target - 1e-12) {
    const double dr = std::min(prm.newton.max_reduction_step / std::pow(2.0, cut), target - red);
    const SnapshotData before = save();
    std::string why;
    if (try_step(dr, load, steps == 0 || cut > 0, why, report)) {
      ++report.steps;
      if (cut > 0) --cut;
      remesh_if_needed(report);
      check_mesh_quality();
      continue;
    }
    restore(before);
    ++report.cuts;
    if (++cut > prm.newton.max_cuts) throw_step_failure(why);
  }
  finish_report(load, report);
  return report;
}

// ------------------------------------------------------------------------------ remeshing

// Remesh when the quality or the smallest corner angle is below its threshold and has also
// dropped to 90 % of its value after the last remesh (a bad angle between two kept boundary
// edges survives any remesh; this stops remeshing it every step).
bool CapsuleSolver::Impl::needs_remesh() const {
  if (generation >= prm.remesh.max_remeshes) return false;
  const double q = mesh_quality(), a = min_corner_angle();
  return (q < prm.remesh.quality && q < 0.9 * quality_ref) ||
         (a < prm.remesh.min_angle && a < 0.9 * angle_ref);
}

// A new mesh inside the current boundary (remesh_step.h). Boundary nodes keep their positions,
// die contacts, axis and interface roles; velocities and the effective strain are transferred
// (field_transfer.h). The capsule's and the magnet's volumes are checked across the transfer.
double CapsuleSolver::Impl::remesh() {
  const double capsule_before = capsule_volume(), magnet_before = magnet_volume();
  const double strain_before = strain_integral();
  const auto xs = vertex_positions();
  const internal::MeshTopology old{xs, topology.cells};
  std::vector<double> old_vx(xs.size()), old_vy(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    old_vx[i] = v(vdofs[i][0]);
    old_vy[i] = v(vdofs[i][1]);
  }
  const internal::RemeshedMesh fresh = internal::remesh_inside_boundary(
      xs, internal::boundary_loop(boundary_edges, xs),
      {on_axis, on_interface, reported, contact, chain}, prm.mesh.element_size, prm.remesh.mesher);
  chain = fresh.roles.chain;
  rebuild({fresh.vertices, fresh.cells});
  on_axis = fresh.roles.on_axis;
  on_interface = fresh.roles.on_interface;
  reported = fresh.roles.reported;
  contact = fresh.roles.contact;
  transfer_fields(old, old_vx, old_vy, fresh.from);
  ++generation;
  fresh_mesh = true;
  quality_ref = mesh_quality();
  angle_ref = min_corner_angle();

  const double dc = std::abs(capsule_volume() / capsule_before - 1.0);
  const double dm = magnet_before > 0.0 ? std::abs(magnet_volume() / magnet_before - 1.0) : 0.0;
  const double change = std::max(dc, dm);
  if (!(change <= prm.remesh.volume_tolerance)) {
    std::ostringstream s;
    s << "remesh " << generation << " at " << 100 * red
      << " % reduction changed the capsule volume by " << dc << " and the magnet volume by " << dm
      << " (relative), more than "
      << "fem.remesh_volume_tolerance = " << prm.remesh.volume_tolerance;
    throw std::runtime_error(s.str());
  }
  last_strain_transfer = strain_before > 0.0 ? strain_integral() / strain_before - 1.0 : 0.0;
  return change;
}

// Onto the rebuilt mesh: the velocities at the new nodes (kept at the old boundary nodes; the
// first guess of the next step), the strain at the new quadrature points; the contact nodes'
// data restart (the friction stress at the old mesh's largest).
void CapsuleSolver::Impl::transfer_fields(const internal::MeshTopology& old_mesh,
                                          const std::vector<double>& old_vx,
                                          const std::vector<double>& old_vy,
                                          const std::vector<int>& from) {
  const QuadMesh old{old_mesh.vertices, old_mesh.cells};
  const std::vector<Vec2> x = vertex_positions();
  const std::size_t nv = x.size();
  const PointLocator locator(old);
  const auto vx = interpolate(old, locator, old_vx, x);
  const auto vy = interpolate(old, locator, old_vy, x);
  for (std::size_t i = 0; i < nv; ++i) {
    v(vdofs[i][0]) = from[i] >= 0 ? old_vx[static_cast<unsigned>(from[i])] : vx[i];
    v(vdofs[i][1]) = from[i] >= 0 ? old_vy[static_cast<unsigned>(from[i])] : vy[i];
  }
  strain = interpolate(old, locator, gauss_to_nodes(old, strain, 0.0), quadrature_points());
  rate.assign(strain.size(), 0.0);
  cell_stress.assign(tria.n_active_cells(), {0, 0, 0, 0});
  const double k0 = node_k.empty() ? 0.0 : *std::max_element(node_k.begin(), node_k.end());
  node_k.assign(nv, k0);
  node_normal.assign(nv, 0.0);
  node_area.assign(nv, 0.0);
  node_friction.assign(nv, 0.0);
  setup_constraints();
  constraints.distribute(v);
}

// ------------------------------------------------------------------------------ measures

std::vector<Vec2> CapsuleSolver::Impl::chain_points(double dt) const {
  std::vector<Vec2> p;
  p.reserve(chain.size());
  const auto& x = tria.get_vertices();
  for (const unsigned c : chain) {
    Vec2 q{x[c][0], x[c][1]};
    if (dt != 0.0) {
      q.x += dt * v(vdofs[c][0]);
      q.y += dt * v(vdofs[c][1]);
    }
    p.push_back(q);
  }
  return p;
}

// Vertical force on the upper die (compression positive), whole body: the die's normal
// reactions plus the friction forces, both along y.
double CapsuleSolver::Impl::die_load() const {
  double f = 0.0;
  const auto tg = dies.tangent(internal::kUpperDie);
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] == internal::kUpperDie)
      f -= residual_full(vdofs[i][1]) - node_friction[i] * tg[1];
  return sym * f;
}

double CapsuleSolver::Impl::magnet_volume() const {
  if (!has_cavity()) return 0.0;
  return sym * internal::cavity_volume(chain_points(0.0), axisymmetric, weight_thickness).volume;
}

std::vector<Vec2> CapsuleSolver::Impl::reported_points() const {
  return internal::reported_points(chain_points(0.0), chain, reported);
}

std::size_t CapsuleSolver::Impl::interface_segments() const {
  std::size_t m = 0;
  for (const unsigned c : chain) m += reported[c] ? 1 : 0;
  return internal::interface_segment_count(m, axisymmetric);
}

// ------------------------------------------------------------------------------ save/restore

SnapshotData CapsuleSolver::Impl::save() const {
  SnapshotData s;
  s.mesh.cells = topology.cells;
  s.mesh.vertices = vertex_positions();
  s.on_axis = on_axis;
  s.on_interface = on_interface;
  s.reported = reported;
  s.on_boundary = on_boundary;
  s.contact = contact;
  s.chain = chain;
  s.strain = strain;
  s.velocity.assign(v.begin(), v.end());
  s.node_k = node_k;
  s.node_normal = node_normal;
  s.node_area = node_area;
  s.lambda = lam;
  s.reduction = red;
  s.time = t;
  s.cavity_volume0 = cavity_volume0;
  s.steps = steps;
  s.generation = generation;
  s.quality_ref = quality_ref;
  s.angle_ref = angle_ref;
  return s;
}

void CapsuleSolver::Impl::restore(const SnapshotData& s) {
  if (s.mesh.cells == topology.cells)
    set_vertex_positions(s.mesh.vertices);
  else
    rebuild(s.mesh);
  on_axis = s.on_axis;
  on_interface = s.on_interface;
  reported = s.reported;
  on_boundary = s.on_boundary;
  contact = s.contact;
  chain = s.chain;
  strain = s.strain;
  rate.assign(strain.size(), 0.0);
  cell_stress.resize(topology.cells.size());
  std::copy(s.velocity.begin(), s.velocity.end(), v.begin());
  node_k = s.node_k;
  node_normal = s.node_normal;
  node_area = s.node_area;
  node_friction.assign(node_k.size(), 0.0);
  lam = s.lambda;
  red = s.reduction;
  t = s.time;
  cavity_volume0 = s.cavity_volume0;
  steps = s.steps;
  generation = s.generation;
  quality_ref = s.quality_ref;
  angle_ref = s.angle_ref;
}

// ------------------------------------------------------------------------------ public face

void set_thread_limit(unsigned threads) {
  dealii::MultithreadInfo::set_thread_limit(threads == 0 ? dealii::numbers::invalid_unsigned_int
                                                         : threads);
}
unsigned thread_count() {
  return dealii::MultithreadInfo::n_threads();
}

CapsuleSolver::CapsuleSolver(const Parameters& parameters)
    : impl_(std::make_unique<Impl>(parameters)) {}
CapsuleSolver::~CapsuleSolver() = default;

IncrementReport CapsuleSolver::advance_to(double reduction, std::optional<double> pressure) {
  internal::CavityLoad load;
  load.pressure = pressure;
  return impl_->advance_to(reduction, load);
}
IncrementReport CapsuleSolver::advance_with_segment_pressures(
    double reduction, const std::vector<double>& segment_pressure) {
  const std::vector<double> half = internal::half_segment_pressures(
      segment_pressure, impl_->interface_segments(), impl_->axisymmetric);
  if (half.empty()) return impl_->advance_to(reduction, internal::CavityLoad{});  // no cavity
  // The mean over the interface the pressures were given on, i.e. at the start.
  internal::CavityLoad load;
  load.pressure =
      internal::mean_segment_pressure(impl_->reported_points(), half, impl_->axisymmetric);
  for (const double p : half) load.segment_deviation.push_back(p - *load.pressure);
  return impl_->advance_to(reduction, load);
}
std::size_t CapsuleSolver::interface_segments() const {
  return impl_->interface_segments();
}
double CapsuleSolver::reduction() const {
  return impl_->red;
}
double CapsuleSolver::time() const {
  return impl_->t;
}
double CapsuleSolver::upper_die_height() const {
  return impl_->die_y(internal::kUpperDie, 0.0);
}
double CapsuleSolver::lower_die_height() const {
  return impl_->die_y(internal::kLowerDie, 0.0);
}
double CapsuleSolver::magnet_volume() const {
  return impl_->magnet_volume();
}
double CapsuleSolver::capsule_volume() const {
  return impl_->capsule_volume();
}
double CapsuleSolver::mesh_quality() const {
  return impl_->mesh_quality();
}
double CapsuleSolver::cavity_wall_normal_stress() const {
  return impl_->cavity_wall_normal_stress();
}
double CapsuleSolver::lambda() const {
  return impl_->lam;
}
std::size_t CapsuleSolver::n_cells() const {
  return impl_->tria.n_active_cells();
}
std::size_t CapsuleSolver::n_dofs() const {
  return impl_->dof.n_dofs();
}

std::vector<Vec2> CapsuleSolver::interface_polygon() const {
  if (impl_->axisymmetric) return impl_->reported_points();  // the meridian profile
  return internal::mirrored_polygon(impl_->reported_points());
}

std::vector<Vec2> CapsuleSolver::outer_boundary() const {
  std::vector<Vec2> out;
  const auto x = impl_->vertex_positions();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (impl_->on_boundary[i] && !impl_->on_interface[i]) out.push_back(x[i]);
  return out;
}

double CapsuleSolver::max_outer_x() const {
  double m = 0.0;
  for (const Vec2 p : outer_boundary()) m = std::max(m, p.x);
  return m;
}

double CapsuleSolver::min_inner_x() const {
  double m = 1e300;
  for (const Vec2 p : outer_boundary()) m = std::min(m, p.x);
  return m;
}

double CapsuleSolver::mean_effective_strain() const {
  return impl_->strain_integral() / impl_->capsule_volume();
}

CapsuleSolver::MeshFields CapsuleSolver::mesh_fields() const {
  const Impl& m = *impl_;
  MeshFields f;
  f.vertices = m.vertex_positions();
  f.generation = m.generation;
  const std::size_t nc = m.topology.cells.size();
  f.cells.reserve(nc);
  for (const auto& c : m.topology.cells) f.cells.push_back({c[0], c[1], c[3], c[2]});
  f.effective_strain.assign(nc, 0.0);
  f.strain_rate.assign(nc, 0.0);
  f.flow_stress.assign(nc, 0.0);
  f.mean_stress.assign(nc, 0.0);
  for (std::size_t c = 0; c < nc; ++c) {
    for (unsigned q = 0; q < internal::kQ; ++q) {
      const double eps = m.strain[c * internal::kQ + q], r = m.rate[c * internal::kQ + q];
      f.effective_strain[c] += eps / internal::kQ;
      f.strain_rate[c] += r / internal::kQ;
      f.flow_stress[c] +=
          flow_stress(m.prm.material, eps, std::max(r, m.prm.material.cutoff_strain_rate)) /
          internal::kQ;
    }
    const auto& st = m.cell_stress[c];
    f.mean_stress[c] = (st[0] + st[1] + st[2]) / 3.0;
  }
  return f;
}
unsigned CapsuleSolver::remeshes() const {
  return impl_->generation;
}
double CapsuleSolver::min_corner_angle() const {
  return impl_->min_corner_angle();
}
double CapsuleSolver::strain_integral() const {
  return impl_->strain_integral();
}
double CapsuleSolver::remesh() {
  return impl_->remesh();
}
double CapsuleSolver::last_strain_transfer() const {
  return impl_->last_strain_transfer;
}

std::unique_ptr<CapsuleSolver::Snapshot> CapsuleSolver::save() const {
  return std::make_unique<SnapshotData>(impl_->save());
}
void CapsuleSolver::restore(const Snapshot& snapshot) {
  impl_->restore(dynamic_cast<const SnapshotData&>(snapshot));
}

}  // namespace mushy::fem::capsule
