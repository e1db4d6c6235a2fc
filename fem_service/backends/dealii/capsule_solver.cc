// The capsule FEM. This is the only translation unit that includes deal.II headers.
//
// The driver reads as the algorithm (advance_to):
//   while the target reduction is not reached:
//     save the state; try_step(dr) = { set up die constraints; Newton (direct iterations for
//     the first guess, then Newton-Raphson with line search) on the functional [2.7];
//     release nodes whose die force turned tensile and re-solve; move the mesh; integrate the
//     effective strain; put nodes that reached a die into contact };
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
#include "fem_service/backends/dealii/capsule_solver.h"

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "fem_service/backends/dealii/field_transfer.h"
#include "fem_service/backends/dealii/remesher.h"

namespace mushy::fem::capsule {

using dealii::types::global_dof_index;
using Point = dealii::Point<2>;

namespace internal {

constexpr int kNoDie = 0, kLowerDie = 1, kUpperDie = 2;
constexpr unsigned kQ = 4;  // quadrature points per cell (2 x 2 Gauss)
// Numbers the remeshing work folders of this process (several solvers may live in one).
std::atomic<unsigned> remesh_serial{0};
// A converged velocity above this many die speeds is taken as a spurious root (upsetting moves
// material at a few die speeds at most).
constexpr double kRunawayFactor = 30.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The plain description of a mesh: what a snapshot stores and what a triangulation is built from.
struct MeshTopology {
  std::vector<Vec2> vertices;
  std::vector<std::array<unsigned, 4>> cells;  // deal.II vertex order: (0,0) (1,0) (0,1) (1,1)
  bool operator==(const MeshTopology& o) const { return cells == o.cells; }
};

// One edge p -> q of a closed chain's volume: c = int P(x) dy along the edge, its gradient and
// Hessian in (px, py, qx, qy).
struct EdgeTerm {
  double value = 0.0;
  std::array<double, 4> gradient{};
  std::array<std::array<double, 4>, 4> hessian{};
};

EdgeTerm edge_term(const Point& p, const Point& q, bool axisymmetric, double thickness) {
  EdgeTerm e;
  const double xi = p[0], yi = p[1], xj = q[0], yj = q[1], dy = yj - yi;
  auto& h = e.hessian;
  if (axisymmetric) {
    const double k = std::numbers::pi / 3.0, s = xi * xi + xi * xj + xj * xj;
    e.value = k * dy * s;
    e.gradient = {k * dy * (2 * xi + xj), -k * s, k * dy * (xi + 2 * xj), k * s};
    h[0][0] = h[2][2] = 2 * k * dy;
    h[0][2] = h[2][0] = k * dy;
    h[0][1] = h[1][0] = -k * (2 * xi + xj);
    h[0][3] = h[3][0] = k * (2 * xi + xj);
    h[2][1] = h[1][2] = -k * (xi + 2 * xj);
    h[2][3] = h[3][2] = k * (xi + 2 * xj);
  } else {
    const double t = thickness;
    e.value = 0.5 * t * dy * (xi + xj);
    e.gradient = {0.5 * t * dy, -0.5 * t * (xi + xj), 0.5 * t * dy, 0.5 * t * (xi + xj)};
    h[0][1] = h[1][0] = h[2][1] = h[1][2] = -0.5 * t;
    h[0][3] = h[3][0] = h[2][3] = h[3][2] = 0.5 * t;
  }
  return e;
}

// The cavity's volume as sum over the closed chain of int P(x) dy (Green), its gradient and the
// Hessian of each segment, for the chain's node positions p. Plane strain P = t x (area x t),
// axisymmetric P = pi x^2 (volume of revolution).
struct CavityVolume {
  double volume = 0.0;
  std::vector<std::array<double, 2>> gradient;                // per chain node
  std::vector<std::array<std::array<double, 4>, 4>> hessian;  // per segment (xi, yi, xj, yj)
};

CavityVolume cavity_volume(const std::vector<Point>& p, bool axisymmetric, double thickness) {
  CavityVolume c;
  const std::size_t n = p.size();
  c.gradient.assign(n, {0.0, 0.0});
  c.hessian.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = s, j = (s + 1) % n;
    const EdgeTerm e = edge_term(p[i], p[j], axisymmetric, thickness);
    c.volume += e.value;
    c.gradient[i][0] += e.gradient[0];
    c.gradient[i][1] += e.gradient[1];
    c.gradient[j][0] += e.gradient[2];
    c.gradient[j][1] += e.gradient[3];
    c.hessian[s] = e.hessian;
  }
  return c;
}

// D of eps_bar^2 = e^T D e for e = (xx, yy, zz or hoop, engineering shear) [2.7]:
// (2/3) eps'_ij eps'_ij + eps_v^2 / g.
std::array<double, 4> apply_d(const std::array<double, 4>& e, double g) {
  const double ev = e[0] + e[1] + e[2];
  std::array<double, 4> d{};
  for (int k = 0; k < 3; ++k) d[k] = (2.0 / 3.0) * (e[k] - ev / 3.0) + ev / g;
  d[3] = e[3] / 3.0;
  return d;
}

// What the cavity's wall carries: the volume constraint (no pressure), a prescribed uniform
// pressure, or that plus a deviation per reported interface segment of the modelled half (the
// chain's edges take their segment's value, so it survives remeshing's subdivision of the chain).
struct CavityLoad {
  std::optional<double> pressure;         // Pa, compression positive
  std::vector<double> segment_deviation;  // Pa per reported segment of the half, from `pressure`
  bool per_segment() const { return !segment_deviation.empty(); }
};

// The volume that edge a -> b of the counter-clockwise cavity wall sweeps into the cavity when
// its ends move to a1, b1 (straight paths): minus Green's integral around the quadrilateral
// a b b1 a1, S = c(a1, b1) - c(a, b) + c(a, a1) - c(b, b1); exact for linear motion, since the
// swept region is bounded by those four straight edges. Gradient and Hessian in
// (a1x, a1y, b1x, b1y).
EdgeTerm swept_volume(const Point& a, const Point& b, const Point& a1, const Point& b1,
                      bool axisymmetric, double thickness) {
  EdgeTerm s = edge_term(a1, b1, axisymmetric, thickness);
  const EdgeTerm ta = edge_term(a, a1, axisymmetric, thickness);
  const EdgeTerm tb = edge_term(b, b1, axisymmetric, thickness);
  s.value += ta.value - tb.value - edge_term(a, b, axisymmetric, thickness).value;
  for (unsigned u = 0; u < 2; ++u) {
    s.gradient[u] += ta.gradient[2 + u];
    s.gradient[2 + u] -= tb.gradient[2 + u];
    for (unsigned w = 0; w < 2; ++w) {
      s.hessian[u][w] += ta.hessian[2 + u][2 + w];
      s.hessian[2 + u][2 + w] -= tb.hessian[2 + u][2 + w];
    }
  }
  return s;
}

}  // namespace internal

CapsuleSolver::Snapshot::~Snapshot() = default;

namespace internal {
struct SnapshotData final : CapsuleSolver::Snapshot {
  internal::MeshTopology mesh;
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

  // ---- dies
  double x_ref = 0.0;  // where both dies first touch the capsule (axis or outer edge)
  double die_y(int die, double x) const {
    const double tn = std::tan(prm.dies.angle);
    const double h = prm.geometry.height * (1.0 - red);
    return die == internal::kLowerDie ? (x - x_ref) * tn : h - (x - x_ref) * tn;
  }
  std::array<double, 2> die_normal(int die) const {  // into the capsule
    const double s = std::sin(prm.dies.angle), c = std::cos(prm.dies.angle);
    return die == internal::kLowerDie ? std::array<double, 2>{-s, c}
                                      : std::array<double, 2>{-s, -c};
  }
  std::array<double, 2> die_tangent(int die) const {
    const double s = std::sin(prm.dies.angle), c = std::cos(prm.dies.angle);
    return die == internal::kLowerDie ? std::array<double, 2>{c, s} : std::array<double, 2>{c, -s};
  }
  std::array<double, 2> die_velocity(int die) const {
    return die == internal::kLowerDie ? std::array<double, 2>{0.0, 0.0}
                                      : std::array<double, 2>{0.0, -prm.dies.speed};
  }

  // ---- steps of the algorithm
  void make_initial_mesh();
  void rebuild(const internal::MeshTopology& mesh);
  void set_vertex_positions(const std::vector<Vec2>& x);
  std::vector<Vec2> vertex_positions() const;
  void find_boundary();
  void setup_constraints();
  void initial_guess();
  void compute_contact_areas();
  enum class Mode { kNewton, kSecant, kResidual };
  void assemble(double dt, const internal::CavityLoad& load, Mode mode);
  void assemble_segment_deviations(double dt, const std::vector<double>& deviation,
                                   bool want_matrix);
  bool solve_newton(double dt, const internal::CavityLoad& load, bool first_guess,
                    std::string& why);
  unsigned release_tensile_nodes();
  bool try_step(double dr, const internal::CavityLoad& load, bool first_guess, std::string& why,
                IncrementReport& report);
  void move_mesh(double dt);
  unsigned detect_new_contacts();
  bool needs_remesh() const;
  std::vector<unsigned> boundary_loop() const;
  double remesh();
  double strain_integral() const;

  // ---- measures
  std::vector<Point> chain_points(double dt) const;
  double magnet_volume() const;
  double capsule_volume() const;
  double mesh_quality() const;
  double min_corner_angle() const;
  double die_load() const;
  double cavity_wall_normal_stress() const;
  // Reported interface nodes in the chain, and the interface's segments (whole width).
  std::size_t reported_nodes() const;
  std::size_t interface_segments() const;
  // The whole width's segment pressures -> the modelled half's (mean of mirror images), checked.
  std::vector<double> half_segment_pressures(const std::vector<double>& segment_pressure) const;
  double mean_segment_pressure(const std::vector<double>& half) const;

  SnapshotData save() const;
  void restore(const SnapshotData& s);
};

// ------------------------------------------------------------------------------ set-up

CapsuleSolver::Impl::Impl(const Parameters& p) : prm(p) {
  prm.validate();
  axisymmetric = prm.geometry.dimension == Dimension::kAxisymmetric;
  sym = axisymmetric ? 1.0 : 2.0;
  weight_thickness = prm.geometry.thickness;
  // Concave dies first touch the capsule at its outer edge, convex and flat ones on the axis.
  x_ref = prm.dies.angle > 0.0 ? prm.geometry.width / 2 : 0.0;
  make_initial_mesh();
  initial_guess();
  quality_ref = mesh_quality();
  angle_ref = min_corner_angle();
}

// A structured mesh of the right half: grid lines at the cavity's edges, cells inside the cavity
// left out. The cavity wall is walked counter-clockwise (bottom, side, top) for the chain.
void CapsuleSolver::Impl::make_initial_mesh() {
  const auto& g = prm.geometry;
  const double w2 = g.width / 2, a = g.cavity_width / 2, h = g.height;
  const bool cavity = a > 0.0;
  const bool through = cavity && g.through_hole;
  const double y0 = through ? 0.0 : (h - g.cavity_height) / 2, y1 = h - y0;
  const auto lines = [&](std::vector<double> breaks) {
    std::vector<double> out{breaks.front()};
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double len = breaks[k + 1] - breaks[k];
      const int n = std::max(1, static_cast<int>(std::lround(len / prm.mesh.element_size)));
      for (int i = 1; i < n; ++i) out.push_back(breaks[k] + len * i / n);
      out.push_back(breaks[k + 1]);  // exactly: the cavity's corners are found by value
    }
    return out;
  };
  const std::vector<double> xs = !cavity   ? lines({0.0, w2})
                                 : through ? lines({a, w2})
                                           : lines({0.0, a, w2});
  const std::vector<double> ys = (!cavity || through) ? lines({0.0, h}) : lines({0.0, y0, y1, h});
  const auto nx = xs.size(), ny = ys.size();
  const auto inside = [&](double x, double y) {
    return cavity && !through && x < a && y > y0 && y < y1;
  };
  std::vector<int> id(nx * ny, -1);
  internal::MeshTopology mesh;
  std::vector<std::array<std::size_t, 4>> grid_cells;
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      if (inside((xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2)) continue;
      grid_cells.push_back({j * nx + i, j * nx + i + 1, (j + 1) * nx + i, (j + 1) * nx + i + 1});
    }
  for (const auto& c : grid_cells) {
    std::array<unsigned, 4> cell{};
    for (int k = 0; k < 4; ++k) {
      if (id[c[k]] < 0) {
        id[c[k]] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back({xs[c[k] % nx], ys[c[k] / nx]});
      }
      cell[k] = static_cast<unsigned>(id[c[k]]);
    }
    mesh.cells.push_back(cell);
  }
  const std::size_t nv = mesh.vertices.size();
  on_axis.assign(nv, 0);
  on_interface.assign(nv, 0);
  reported.assign(nv, 0);
  for (std::size_t k = 0; k < nv; ++k) on_axis[k] = mesh.vertices[k].x == 0.0;
  chain.clear();
  if (cavity && !through) {
    const auto find = [&](double v, const std::vector<double>& l) {
      return static_cast<std::size_t>(std::find(l.begin(), l.end(), v) - l.begin());
    };
    const std::size_t ia = find(a, xs), j0 = find(y0, ys), j1 = find(y1, ys);
    for (std::size_t i = 0; i <= ia; ++i) chain.push_back(static_cast<unsigned>(id[j0 * nx + i]));
    for (std::size_t j = j0 + 1; j <= j1; ++j)
      chain.push_back(static_cast<unsigned>(id[j * nx + ia]));
    for (std::size_t i = ia; i-- > 0;) chain.push_back(static_cast<unsigned>(id[j1 * nx + i]));
    for (const unsigned c : chain) on_interface[c] = 1;
    reported = on_interface;
  }
  rebuild(mesh);
  strain.assign(mesh.cells.size() * internal::kQ, 0.0);
  rate.assign(strain.size(), 0.0);
  cell_stress.assign(mesh.cells.size(), {0, 0, 0, 0});
  contact.assign(nv, internal::kNoDie);
  // Nodes on a die face (within a hair of it) start in contact.
  const double tol = 1e-9 * g.height;
  for (std::size_t k = 0; k < nv; ++k) {
    if (!on_boundary[k] || on_interface[k]) continue;
    const Vec2 x = mesh.vertices[k];
    if (x.y <= die_y(internal::kLowerDie, x.x) + tol) contact[k] = internal::kLowerDie;
    if (x.y >= die_y(internal::kUpperDie, x.x) - tol) contact[k] = internal::kUpperDie;
  }
  // The flow stress at the nominal strain rate: the friction stress of the first iteration.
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
  std::vector<Point> points;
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

void CapsuleSolver::Impl::find_boundary() {
  on_boundary.assign(tria.n_vertices(), 0);
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < 4; ++f)
      if (cell->face(f)->at_boundary())
        for (unsigned k = 0; k < 2; ++k) on_boundary[cell->face(f)->vertex_index(k)] = 1;
}

std::vector<Vec2> CapsuleSolver::Impl::vertex_positions() const {
  std::vector<Vec2> x;
  x.reserve(tria.n_vertices());
  for (const Point& p : tria.get_vertices()) x.push_back({p[0], p[1]});
  return x;
}

void CapsuleSolver::Impl::set_vertex_positions(const std::vector<Vec2>& x) {
  std::vector<char> done(tria.n_vertices(), 0);
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned k = 0; k < 4; ++k) {
      const unsigned i = cell->vertex_index(k);
      if (done[i]) continue;
      done[i] = 1;
      cell->vertex(k) = Point(x[i].x, x[i].y);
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
    const auto n = die_normal(contact[i]);
    const auto vd = die_velocity(contact[i]);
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

// The die face each contact node stands for: half of each boundary edge that lies on that die
// (axisymmetric: the edge's half swept around the axis).
void CapsuleSolver::Impl::compute_contact_areas() {
  std::fill(node_area.begin(), node_area.end(), 0.0);
  const auto& x = tria.get_vertices();
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < 4; ++f) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      const unsigned i = face->vertex_index(0), j = face->vertex_index(1);
      if (contact[i] == internal::kNoDie || contact[i] != contact[j]) continue;
      const double len = x[i].distance(x[j]);
      if (axisymmetric) {
        const double ri = x[i][0], rj = x[j][0];
        node_area[i] += std::numbers::pi * len * (3 * ri + rj) / 4;
        node_area[j] += std::numbers::pi * len * (ri + 3 * rj) / 4;
      } else {
        node_area[i] += weight_thickness * len / 2;
        node_area[j] += weight_thickness * len / 2;
      }
    }
}

std::vector<Point> CapsuleSolver::Impl::chain_points(double dt) const {
  std::vector<Point> p;
  p.reserve(chain.size());
  const auto& x = tria.get_vertices();
  for (const unsigned c : chain) {
    Point q = x[c];
    if (dt != 0.0) {
      q[0] += dt * v(vdofs[c][0]);
      q[1] += dt * v(vdofs[c][1]);
    }
    p.push_back(q);
  }
  return p;
}

// ------------------------------------------------------------------------------ assembly

// Residual R = dPhi/dv (condensed with zero_constraints, and in full for the reactions), the
// volume constraint's value and gradient, and in the Newton / secant modes the matrix: the
// consistent tangent, or the secant (sigma/eps_dot) D of the direct iteration.
void CapsuleSolver::Impl::assemble(double dt, const internal::CavityLoad& load, Mode mode) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool want_matrix = mode != Mode::kResidual;
  if (want_matrix) matrix = 0.0;
  residual = 0.0;
  residual_full = 0.0;
  grad_g = 0.0;
  grad_g_full = 0.0;
  cavity_force_full = 0.0;
  plastic_power = 0.0;
  friction_power = 0.0;
  const auto& mat = prm.material;
  const double g = mat.compressibility, m = mat.rate_exponent;

  dealii::FEValues<2> fev(fe, quadrature,
                          dealii::update_values | dealii::update_gradients |
                              dealii::update_quadrature_points | dealii::update_JxW_values);
  constexpr unsigned nd = 8;
  std::vector<global_dof_index> ldofs(nd);
  dealii::FullMatrix<double> ke(nd, nd);
  dealii::Vector<double> re(nd);
  std::vector<double> nsum(tria.n_vertices(), 0.0), nw(tria.n_vertices(), 0.0);

  for (const auto& cell : dof.active_cell_iterators()) {
    fev.reinit(cell);
    cell->get_dof_indices(ldofs);
    const unsigned c = cell->active_cell_index();
    double vl[nd];
    for (unsigned i = 0; i < nd; ++i) vl[i] = v(ldofs[i]);
    // B (rows xx, yy, zz/hoop, shear) per quadrature point, then the mean dilatation.
    double b[internal::kQ][4][nd] = {};
    double dv[internal::kQ];
    double bvol[nd] = {};
    double vol = 0.0;
    for (unsigned q = 0; q < internal::kQ; ++q) {
      const double r = fev.quadrature_point(q)[0];
      dv[q] = fev.JxW(q) * section_weight(r);
      vol += dv[q];
      for (unsigned i = 0; i < nd; ++i) {
        const unsigned comp = fe.system_to_component_index(i).first;
        const auto grad = fev.shape_grad(i, q);
        if (comp == 0) {
          b[q][0][i] = grad[0];
          b[q][2][i] = axisymmetric ? fev.shape_value(i, q) / r : 0.0;
          b[q][3][i] = grad[1];
        } else {
          b[q][1][i] = grad[1];
          b[q][3][i] = grad[0];
        }
        bvol[i] += (b[q][0][i] + b[q][1][i] + b[q][2][i]) * dv[q];
      }
    }
    for (unsigned i = 0; i < nd; ++i) bvol[i] /= vol;
    for (unsigned q = 0; q < internal::kQ; ++q)
      for (unsigned i = 0; i < nd; ++i) {
        const double tr = b[q][0][i] + b[q][1][i] + b[q][2][i];
        for (int k = 0; k < 3; ++k) b[q][k][i] += (bvol[i] - tr) / 3.0;
      }

    ke = 0.0;
    re = 0.0;
    std::array<double, 4> mean_stress{0, 0, 0, 0};
    double mean_sigma = 0.0;
    for (unsigned q = 0; q < internal::kQ; ++q) {
      std::array<double, 4> e{0, 0, 0, 0};
      for (unsigned k = 0; k < 4; ++k)
        for (unsigned i = 0; i < nd; ++i) e[k] += b[q][k][i] * vl[i];
      const auto de = internal::apply_d(e, g);
      double rate2 = 0.0;
      for (unsigned k = 0; k < 4; ++k) rate2 += e[k] * de[k];
      const double eq_rate = std::sqrt(std::max(rate2, 0.0));
      const double eps = strain[c * internal::kQ + q];
      // sigma_bar / eps_dot_bar, and the tangent's extra term (m - 1) / eps_dot^2 (De)(De)^T.
      double ratio, beta = 0.0;
      if (eq_rate > mat.cutoff_strain_rate) {
        ratio = flow_stress(mat, eps, eq_rate) / eq_rate;
        if (mode == Mode::kNewton) beta = (m - 1.0) / rate2;
      } else {
        ratio = flow_stress(mat, eps, mat.cutoff_strain_rate) / mat.cutoff_strain_rate;
      }
      rate[c * internal::kQ + q] = eq_rate;
      std::array<double, 4> sigma;
      for (unsigned k = 0; k < 4; ++k) sigma[k] = ratio * de[k];
      for (unsigned k = 0; k < 4; ++k) {
        plastic_power += sigma[k] * e[k] * dv[q];
        mean_stress[k] += sigma[k] * dv[q];
      }
      mean_sigma += ratio * eq_rate * dv[q];
      for (unsigned i = 0; i < nd; ++i) {
        double s = 0.0;
        for (unsigned k = 0; k < 4; ++k) s += b[q][k][i] * sigma[k];
        re(i) += s * dv[q];
      }
      if (!want_matrix) continue;
      double db[nd][4], deb[nd];
      for (unsigned j = 0; j < nd; ++j) {
        const std::array<double, 4> bj{b[q][0][j], b[q][1][j], b[q][2][j], b[q][3][j]};
        const auto d = internal::apply_d(bj, g);
        deb[j] = 0.0;
        for (unsigned k = 0; k < 4; ++k) {
          db[j][k] = d[k];
          deb[j] += de[k] * bj[k];
        }
      }
      for (unsigned i = 0; i < nd; ++i)
        for (unsigned j = 0; j < nd; ++j) {
          double s = beta * deb[i] * deb[j];
          for (unsigned k = 0; k < 4; ++k) s += b[q][k][i] * db[j][k];
          ke(i, j) += ratio * s * dv[q];
        }
    }
    for (unsigned k = 0; k < 4; ++k) cell_stress[c][k] = mean_stress[k] / vol;
    for (unsigned k = 0; k < 4; ++k) {
      nsum[cell->vertex_index(k)] += mean_sigma;
      nw[cell->vertex_index(k)] += vol;
    }
    if (want_matrix)
      zero_constraints.distribute_local_to_global(ke, re, ldofs, matrix, residual);
    else
      zero_constraints.distribute_local_to_global(re, ldofs, residual);
    for (unsigned i = 0; i < nd; ++i) residual_full(ldofs[i]) += re(i);
  }
  for (std::size_t i = 0; i < nsum.size(); ++i)
    if (nw[i] > 0.0) node_k[i] = nsum[i] / nw[i] / std::sqrt(3.0);

  // Friction on the die faces: F U(s) with U' = (2/pi) atan(s / u0) [2.7].
  const double u0 = prm.friction.regularisation * prm.dies.speed;
  for (std::size_t i = 0; i < vdofs.size(); ++i) {
    node_friction[i] = 0.0;
    if (contact[i] == internal::kNoDie) continue;
    const auto n = die_normal(contact[i]);
    node_normal[i] = residual_full(vdofs[i][1]) / n[1];  // the die's normal force on the node
    const double force = prm.friction.law == FrictionLaw::kFrictionFactor
                             ? prm.friction.coefficient * node_k[i] * node_area[i]
                             : prm.friction.coefficient * std::max(node_normal[i], 0.0);
    if (force == 0.0) continue;
    const auto tg = die_tangent(contact[i]);
    const auto vd = die_velocity(contact[i]);
    const double s = tg[0] * (v(vdofs[i][0]) - vd[0]) + tg[1] * (v(vdofs[i][1]) - vd[1]);
    const double phi = (2.0 / std::numbers::pi) * std::atan(s / u0);
    const double dphi = (2.0 / std::numbers::pi) * u0 / (u0 * u0 + s * s);
    const double stiff =
        force * (mode == Mode::kSecant && std::abs(s) > 1e-3 * u0 ? phi / s : dphi);
    friction_power += force * phi * s;
    node_friction[i] = force * phi;
    const std::vector<global_dof_index> d{vdofs[i][0], vdofs[i][1]};
    dealii::Vector<double> rf(2);
    dealii::FullMatrix<double> kf(2, 2);
    for (unsigned a = 0; a < 2; ++a) {
      rf(a) = force * phi * tg[a];
      residual_full(d[a]) += rf(a);
      for (unsigned bb = 0; bb < 2; ++bb) kf(a, bb) = stiff * tg[a] * tg[bb];
    }
    if (want_matrix)
      zero_constraints.distribute_local_to_global(kf, rf, d, matrix, residual);
    else
      zero_constraints.distribute_local_to_global(rf, d, residual);
  }

  // The magnet cavity: G, its gradient, and mu (G, grad G, dt Hessian) in R and K.
  g_value = 0.0;
  if (has_cavity()) {
    const auto cv = internal::cavity_volume(chain_points(dt), axisymmetric, weight_thickness);
    g_value = (cv.volume - cavity_volume0) / dt;
    if (load.per_segment()) assemble_segment_deviations(dt, load.segment_deviation, want_matrix);
    const double mu = load.pressure ? -*load.pressure : lam;
    const std::size_t n = chain.size();
    for (std::size_t s = 0; s < n; ++s) {
      const unsigned ni = chain[s], nj = chain[(s + 1) % n];
      const std::vector<global_dof_index> d{vdofs[ni][0], vdofs[ni][1], vdofs[nj][0], vdofs[nj][1]};
      dealii::FullMatrix<double> kc(4, 4);
      for (unsigned a = 0; a < 4; ++a)
        for (unsigned bb = 0; bb < 4; ++bb) kc(a, bb) = mu * dt * cv.hessian[s][a][bb];
      if (want_matrix) zero_constraints.distribute_local_to_global(kc, d, matrix);
    }
    for (std::size_t s = 0; s < n; ++s) {
      const std::vector<global_dof_index> d{vdofs[chain[s]][0], vdofs[chain[s]][1]};
      dealii::Vector<double> gl(2), rl(2);
      for (unsigned a = 0; a < 2; ++a) {
        gl(a) = cv.gradient[s][a];
        rl(a) = mu * gl(a);
        grad_g_full(d[a]) += gl(a);
        residual_full(d[a]) += rl(a);
      }
      zero_constraints.distribute_local_to_global(gl, d, grad_g);
      zero_constraints.distribute_local_to_global(rl, d, residual);
    }
  }
  assembly_seconds += internal::seconds_since(t0);
}

// The cavity wall's edges with their segment's pressure deviation d: -d S_e / dt in the
// functional, so -d grad S_e in R and -d dt Hess S_e in K (S_e depends on v through the end
// positions x + v dt).
void CapsuleSolver::Impl::assemble_segment_deviations(double dt,
                                                      const std::vector<double>& deviation,
                                                      bool want_matrix) {
  const auto start = chain_points(0.0), end = chain_points(dt);
  dealii::FullMatrix<double> ke(4, 4);
  dealii::Vector<double> re(4);
  std::size_t segment = 0;
  for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
    if (e > 0 && reported[chain[e]]) ++segment;
    const double mu = -deviation[segment];
    const auto sw = internal::swept_volume(start[e], start[e + 1], end[e], end[e + 1], axisymmetric,
                                           weight_thickness);
    const unsigned ni = chain[e], nj = chain[e + 1];
    const std::vector<global_dof_index> d{vdofs[ni][0], vdofs[ni][1], vdofs[nj][0], vdofs[nj][1]};
    for (unsigned a = 0; a < 4; ++a) {
      re(a) = mu * sw.gradient[a];
      residual_full(d[a]) += re(a);
      cavity_force_full(d[a]) += re(a);
      for (unsigned b = 0; b < 4; ++b) ke(a, b) = mu * dt * sw.hessian[a][b];
    }
    if (want_matrix)
      zero_constraints.distribute_local_to_global(ke, re, d, matrix, residual);
    else
      zero_constraints.distribute_local_to_global(re, d, residual);
  }
}

// ------------------------------------------------------------------------------ Newton

// Newton-Raphson on the bordered system [K c; c^T 0] [dv; dlambda] = -[R; G], solved by two
// back-substitutions with one factorisation of K. Converged when both the velocity correction
// and the force residual are small (and the cavity's volume is held).
bool CapsuleSolver::Impl::solve_newton(double dt, const internal::CavityLoad& load,
                                       bool first_guess, std::string& why) {
  const auto& np = prm.newton;
  const bool constrained = has_cavity() && !load.pressure;
  dealii::SparseDirectUMFPACK solver;
  dealii::Vector<double> a(dof.n_dofs()), bvec(dof.n_dofs()), dv(dof.n_dofs()), v0;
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
    const auto t0 = std::chrono::steady_clock::now();
    solver.initialize(matrix);
    a = residual;
    a *= -1.0;
    solver.solve(a);
    zero_constraints.distribute(a);
    double dlam = 0.0;
    if (constrained) {
      bvec = grad_g;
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

// A contact node whose die force pulls (tensile) leaves the die.
unsigned CapsuleSolver::Impl::release_tensile_nodes() {
  double scale = 0.0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] != internal::kNoDie) scale = std::max(scale, std::abs(node_normal[i]));
  unsigned released = 0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] != internal::kNoDie && node_normal[i] < -1e-6 * scale) {
      contact[i] = internal::kNoDie;
      ++released;
    }
  return released;
}

// ------------------------------------------------------------------------------ a step

bool CapsuleSolver::Impl::try_step(double dr, const internal::CavityLoad& load, bool first_guess,
                                   std::string& why, IncrementReport& report) {
  const double dt = dr * prm.geometry.height / prm.dies.speed;
  compute_contact_areas();
  for (int round = 0;; ++round) {
    setup_constraints();
    constraints.distribute(v);
    if (!solve_newton(dt, load, first_guess || round > 0 || fresh_mesh, why)) return false;
    const unsigned released = release_tensile_nodes();
    if (released == 0) break;
    report.contact_changes += released;
    if (round == 10) {
      why = "contact did not settle (nodes keep leaving the die)";
      return false;
    }
    compute_contact_areas();
  }
  // The converged step's balance of power: die = plastic + friction + magnet.
  const double mu = load.pressure ? -*load.pressure : lam;
  report.die_load = die_load();
  report.die_power = report.die_load * prm.dies.speed;
  report.plastic_power = sym * plastic_power;
  report.friction_power = sym * friction_power;
  report.magnet_power = has_cavity() ? sym * mu * (grad_g_full * v) : 0.0;
  if (has_cavity() && load.per_segment()) report.magnet_power += sym * (cavity_force_full * v);
  report.magnet_pressure = has_cavity() ? -mu : 0.0;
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
  unsigned added = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!on_boundary[i] || on_interface[i] || contact[i] != internal::kNoDie) continue;
    for (const int die : {internal::kLowerDie, internal::kUpperDie}) {
      const double y = die_y(die, x[i].x);
      if ((die == internal::kLowerDie && x[i].y <= y) ||
          (die == internal::kUpperDie && x[i].y >= y)) {
        x[i].y = y;
        contact[i] = die;
        ++added;
      }
    }
  }
  if (added) set_vertex_positions(x);
  return added;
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
      if (needs_remesh()) {
        report.remesh_volume_change = std::max(report.remesh_volume_change, remesh());
        ++report.remeshes;
      }
      const double q = mesh_quality();
      if (q < prm.mesh.min_quality) {
        std::ostringstream s;
        s << "mesh quality " << q << " fell below fem.min_mesh_quality (" << prm.mesh.min_quality
          << ") at " << 100 * red << " % reduction after " << generation << " remeshes"
          << (generation >= prm.remesh.max_remeshes && prm.remesh.max_remeshes > 0
                  ? " (fem.max_remeshes reached)"
                  : "");
        throw std::runtime_error(s.str());
      }
      continue;
    }
    restore(before);
    ++report.cuts;
    if (++cut > prm.newton.max_cuts) {
      std::ostringstream s;
      s << "the capsule FEM failed at " << 100 * red << " % reduction after " << prm.newton.max_cuts
        << " cuts of the step (fem.max_cuts): " << why;
      throw std::runtime_error(s.str());
    }
  }
  report.reduction = red;
  report.time = t;
  report.magnet_volume = magnet_volume();
  report.capsule_volume = capsule_volume();
  report.mesh_quality = mesh_quality();
  report.newton_iterations = newton_iterations;
  report.assembly_seconds = assembly_seconds;
  report.solve_seconds = solve_seconds;
  if (has_cavity() && load.pressure) report.magnet_pressure = *load.pressure;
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

// The boundary's vertices as one closed loop, counter-clockwise (the body on the left).
std::vector<unsigned> CapsuleSolver::Impl::boundary_loop() const {
  std::vector<std::array<int, 2>> next(tria.n_vertices(), {-1, -1});
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < 4; ++f) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      const unsigned i = face->vertex_index(0), j = face->vertex_index(1);
      (next[i][0] < 0 ? next[i][0] : next[i][1]) = static_cast<int>(j);
      (next[j][0] < 0 ? next[j][0] : next[j][1]) = static_cast<int>(i);
    }
  unsigned start = 0;
  while (start < next.size() && next[start][0] < 0) ++start;
  std::vector<unsigned> loop{start};
  int prev = -1, at = static_cast<int>(start);
  for (;;) {
    const auto& nb = next[static_cast<unsigned>(at)];
    if (nb[1] < 0) throw std::logic_error("capsule mesh: a boundary vertex with one boundary edge");
    const int to = nb[0] != prev ? nb[0] : nb[1];
    if (to == static_cast<int>(start)) break;
    loop.push_back(static_cast<unsigned>(to));
    prev = at;
    at = to;
    if (loop.size() > next.size())
      throw std::logic_error("capsule mesh: the boundary is not a single closed loop");
  }
  const auto& x = tria.get_vertices();
  double area = 0.0;
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Point a = x[loop[k]], b = x[loop[(k + 1) % loop.size()]];
    area += a[0] * b[1] - b[0] * a[1];
  }
  if (area < 0.0) std::reverse(loop.begin(), loop.end());
  return loop;
}

// A new mesh inside the current boundary (remesher.h). Boundary nodes keep their positions, die
// contacts, axis and interface roles; velocities and the effective strain are transferred
// (field_transfer.h). The capsule's and the magnet's volumes are checked across the transfer.
double CapsuleSolver::Impl::remesh() {
  const double capsule_before = capsule_volume(), magnet_before = magnet_volume();
  const double strain_before = strain_integral();
  const auto xs = vertex_positions();
  QuadMesh old{xs, topology.cells};
  const std::vector<double> old_strain = strain;
  std::vector<double> old_vx(xs.size()), old_vy(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    old_vx[i] = v(vdofs[i][0]);
    old_vy[i] = v(vdofs[i][1]);
  }

  // The loop, with an even number of edges: split the longest edge off the interface if needed.
  std::vector<unsigned> loop = boundary_loop();
  std::vector<Vec2> boundary;
  for (const unsigned i : loop) boundary.push_back(xs[i]);
  std::optional<std::size_t> split;  // boundary position of a node added to make the count even
  if (loop.size() % 2 != 0) {
    std::size_t best = loop.size();
    double longest = -1.0;
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const unsigned i = loop[k], j = loop[(k + 1) % loop.size()];
      if (on_interface[i] && on_interface[j]) continue;
      const double len = norm(xs[j] - xs[i]);
      if (len > longest) {
        longest = len;
        best = k;
      }
    }
    boundary.insert(boundary.begin() + static_cast<long>(best) + 1,
                    0.5 * (xs[loop[best]] + xs[loop[(best + 1) % loop.size()]]));
    split = best + 1;
  }
  RemeshRequest request;
  request.boundary = boundary;
  request.element_size = prm.mesh.element_size;
  request.mesher = prm.remesh.mesher;
  request.work_dir = std::filesystem::temp_directory_path() /
                     ("mushy-remesh-" + std::to_string(::getpid()) + "-" +
                      std::to_string(internal::remesh_serial.fetch_add(1)));
  const RemeshResult fresh = remesh_with_gmsh(request);

  // Old index of each boundary vertex (a boundary vertex's new index is its place in the loop);
  // -1 for the split node and the inner nodes.
  const std::size_t nv = fresh.vertices.size(), nb = boundary.size();
  std::vector<int> from(nv, -1);
  for (std::size_t b = 0, k = 0; b < nb; ++b)
    if (b != split) from[b] = static_cast<int>(loop[k++]);
  std::vector<char> axis(nv, 0), iface(nv, 0), rep(nv, 0);
  std::vector<int> die(nv, internal::kNoDie);
  std::vector<int> new_of_old(xs.size(), -1);
  for (std::size_t i = 0; i < nb; ++i) {
    if (from[i] < 0) continue;
    const auto o = static_cast<unsigned>(from[i]);
    new_of_old[o] = static_cast<int>(i);
    axis[i] = on_axis[o];
    iface[i] = on_interface[o];
    rep[i] = reported[o];
    die[i] = contact[o];
  }
  // A node added on the edge between boundary vertices a and c (the split node, the subdivision
  // fall-back's midpoints) takes what both ends share; it is never reported to the DEM.
  const auto on_edge = [&](std::size_t i, std::size_t a, std::size_t c) {
    axis[i] = axis[a] && axis[c];
    iface[i] = iface[a] && iface[c];
    die[i] = die[a] == die[c] ? die[a] : internal::kNoDie;
  };
  if (split) on_edge(*split, *split - 1, (*split + 1) % nb);
  for (std::size_t k = 0; k < nb && !fresh.edge_midpoint.empty(); ++k)
    if (fresh.edge_midpoint[k] >= 0)
      on_edge(static_cast<std::size_t>(fresh.edge_midpoint[k]), k, (k + 1) % nb);
  // The chain in new indices, with the midpoints of its edges when there are any.
  std::vector<unsigned> new_chain;
  for (std::size_t k = 0; k < chain.size(); ++k) {
    const auto c = static_cast<unsigned>(new_of_old[chain[k]]);
    new_chain.push_back(c);
    if (k + 1 == chain.size() || fresh.edge_midpoint.empty()) continue;
    const auto d = static_cast<unsigned>(new_of_old[chain[k + 1]]);
    const std::size_t edge = (c + 1) % nb == d ? c : d;
    if (fresh.edge_midpoint[edge] >= 0)
      new_chain.push_back(static_cast<unsigned>(fresh.edge_midpoint[edge]));
  }
  chain = new_chain;

  internal::MeshTopology mesh{fresh.vertices, fresh.cells};
  rebuild(mesh);
  on_axis = axis;
  on_interface = iface;
  reported = rep;
  contact = die;

  // Velocities at the new nodes (the first guess of the next step), the strain at the new
  // quadrature points.
  const PointLocator locator(old);
  const auto vx = interpolate(old, locator, old_vx, fresh.vertices);
  const auto vy = interpolate(old, locator, old_vy, fresh.vertices);
  for (std::size_t i = 0; i < nv; ++i) {
    v(vdofs[i][0]) = from[i] >= 0 ? old_vx[static_cast<unsigned>(from[i])] : vx[i];
    v(vdofs[i][1]) = from[i] >= 0 ? old_vy[static_cast<unsigned>(from[i])] : vy[i];
  }
  dealii::FEValues<2> fev(fe, quadrature, dealii::update_quadrature_points);
  std::vector<Vec2> qp(tria.n_active_cells() * internal::kQ);
  for (const auto& cell : tria.active_cell_iterators()) {
    fev.reinit(cell);
    for (unsigned q = 0; q < internal::kQ; ++q) {
      const Point p = fev.quadrature_point(q);
      qp[cell->active_cell_index() * internal::kQ + q] = {p[0], p[1]};
    }
  }
  strain = interpolate(old, locator, gauss_to_nodes(old, old_strain, 0.0), qp);
  rate.assign(strain.size(), 0.0);
  cell_stress.assign(tria.n_active_cells(), {0, 0, 0, 0});
  const double k0 = node_k.empty() ? 0.0 : *std::max_element(node_k.begin(), node_k.end());
  node_k.assign(nv, k0);
  node_normal.assign(nv, 0.0);
  node_area.assign(nv, 0.0);
  node_friction.assign(nv, 0.0);
  setup_constraints();
  constraints.distribute(v);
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

template <class F>
double CapsuleSolver::Impl::integrate(F f) const {
  dealii::FEValues<2> fev(fe, quadrature,
                          dealii::update_quadrature_points | dealii::update_JxW_values);
  double s = 0.0;
  for (const auto& cell : dof.active_cell_iterators()) {
    fev.reinit(cell);
    for (unsigned q = 0; q < internal::kQ; ++q)
      s +=
          f(cell->active_cell_index(), q) * fev.JxW(q) * section_weight(fev.quadrature_point(q)[0]);
  }
  return sym * s;
}

double CapsuleSolver::Impl::strain_integral() const {
  return integrate([this](unsigned c, unsigned q) { return strain[c * internal::kQ + q]; });
}

// The smallest interior angle over all cells' corners.
double CapsuleSolver::Impl::min_corner_angle() const {
  double lo = std::numbers::pi;
  const auto& x = tria.get_vertices();
  for (const auto& c : topology.cells) {
    const std::array<unsigned, 4> ring{c[0], c[1], c[3], c[2]};  // counter-clockwise
    for (int k = 0; k < 4; ++k) {
      const Point p = x[ring[k]], a = x[ring[(k + 1) % 4]], b = x[ring[(k + 3) % 4]];
      const dealii::Tensor<1, 2> u = a - p, w = b - p;
      lo = std::min(lo, std::acos(std::clamp(u * w / (u.norm() * w.norm()), -1.0, 1.0)));
    }
  }
  return lo;
}

// ------------------------------------------------------------------------------ measures

// Vertical force on the upper die (compression positive), whole body: the die's normal
// reactions plus the friction forces, both along y.
double CapsuleSolver::Impl::die_load() const {
  double f = 0.0;
  const auto tg = die_tangent(internal::kUpperDie);
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] == internal::kUpperDie)
      f -= residual_full(vdofs[i][1]) - node_friction[i] * tg[1];
  return sym * f;
}

double CapsuleSolver::Impl::magnet_volume() const {
  if (!has_cavity()) return 0.0;
  return sym * internal::cavity_volume(chain_points(0.0), axisymmetric, weight_thickness).volume;
}

double CapsuleSolver::Impl::capsule_volume() const {
  return integrate([](unsigned, unsigned) { return 1.0; });
}

// The worst cell's smallest Jacobian at a quadrature point over its mean: 1 for
// parallelograms, 0 when a cell folds. (Corner Jacobians would read 0 as soon as a side node
// that rolled onto a die makes a corner straight, which the 2 x 2 Gauss rule still integrates.)
double CapsuleSolver::Impl::mesh_quality() const {
  dealii::FEValues<2> fev(fe, quadrature, dealii::update_JxW_values);
  double q = 1.0;
  for (const auto& cell : dof.active_cell_iterators()) {
    fev.reinit(cell);
    double lo = 1e300, mean = 0.0;
    for (unsigned k = 0; k < internal::kQ; ++k) {
      lo = std::min(lo, fev.JxW(k));
      mean += fev.JxW(k) / internal::kQ;
    }
    q = std::min(q, lo / mean);
  }
  return q;
}

double CapsuleSolver::Impl::cavity_wall_normal_stress() const {
  double sum = 0.0, area = 0.0;
  for (const auto& cell : tria.active_cell_iterators())
    for (unsigned f = 0; f < 4; ++f) {
      const auto face = cell->face(f);
      const unsigned i = face->vertex_index(0), j = face->vertex_index(1);
      if (!face->at_boundary() || !on_interface[i] || !on_interface[j]) continue;
      const Point p0 = face->vertex(0), p1 = face->vertex(1);
      Point n(p1[1] - p0[1], p0[0] - p1[0]);
      n /= n.norm();
      if ((0.5 * (p0 + p1) - cell->center()) * n < 0) n *= -1.0;
      const auto& s = cell_stress[cell->active_cell_index()];
      const double snn = n[0] * n[0] * s[0] + n[1] * n[1] * s[1] + 2 * n[0] * n[1] * s[3];
      const double w = p0.distance(p1) * (axisymmetric ? std::numbers::pi * (p0[0] + p1[0]) : 1.0);
      sum += snn * w;
      area += w;
    }
  return area > 0.0 ? sum / area : 0.0;
}

std::size_t CapsuleSolver::Impl::reported_nodes() const {
  std::size_t m = 0;
  for (const unsigned c : chain) m += reported[c] ? 1 : 0;
  return m;
}

// interface_polygon(): the m reported nodes, then the m - 2 mirrored ones between the axis nodes.
std::size_t CapsuleSolver::Impl::interface_segments() const {
  const std::size_t m = reported_nodes();
  return m < 2 ? 0 : 2 * m - 2;
}

// Segment k of the modelled half (reported node k to k + 1) has its mirror image in segment
// n - 1 - k of the whole width's polygon; the symmetric model carries their mean (an
// antisymmetric part would need the whole width modelled).
std::vector<double> CapsuleSolver::Impl::half_segment_pressures(
    const std::vector<double>& segment_pressure) const {
  const std::size_t n = interface_segments();
  if (segment_pressure.size() != n)
    throw std::invalid_argument("segment_pressure has " + std::to_string(segment_pressure.size()) +
                                " values but the interface has " + std::to_string(n) +
                                " segments: give one pressure per InterfaceState segment");
  for (std::size_t k = 0; k < n; ++k)
    if (!std::isfinite(segment_pressure[k]))
      throw std::invalid_argument("segment_pressure[" + std::to_string(k) +
                                  "] is not finite: pressures must be finite numbers (Pa)");
  std::vector<double> half(n / 2);
  for (std::size_t k = 0; k < half.size(); ++k)
    half[k] = 0.5 * (segment_pressure[k] + segment_pressure[n - 1 - k]);
  return half;
}

// Weighted by the reported segments' lengths (axisymmetric: the areas they sweep about the
// axis), written as p_0 + mean(p - p_0) so that equal pressures give exactly that pressure.
double CapsuleSolver::Impl::mean_segment_pressure(const std::vector<double>& half) const {
  const auto all = chain_points(0.0);
  std::vector<Point> p;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (reported[chain[k]]) p.push_back(all[k]);
  double sum = 0.0, weight = 0.0;
  for (std::size_t k = 0; k + 1 < p.size() && k < half.size(); ++k) {
    const double len = p[k].distance(p[k + 1]);
    const double w = axisymmetric ? std::numbers::pi * (p[k][0] + p[k + 1][0]) * len : len;
    sum += (half[k] - half[0]) * w;
    weight += w;
  }
  return weight > 0.0 ? half[0] + sum / weight : half[0];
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
  const std::vector<double> half = impl_->half_segment_pressures(segment_pressure);
  if (half.empty()) return impl_->advance_to(reduction, internal::CavityLoad{});  // no cavity
  // The mean over the interface the pressures were given on, i.e. at the start.
  internal::CavityLoad load;
  load.pressure = impl_->mean_segment_pressure(half);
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
  const auto all = impl_->chain_points(0.0);
  std::vector<Point> p;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (impl_->reported[impl_->chain[k]]) p.push_back(all[k]);
  std::vector<Vec2> out;
  if (p.empty()) return out;
  for (const Point& q : p) out.push_back({q[0], q[1]});
  for (std::size_t k = p.size() - 1; k-- > 1;) out.push_back({-p[k][0], p[k][1]});
  return out;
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
