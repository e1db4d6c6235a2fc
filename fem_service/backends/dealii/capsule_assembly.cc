// Assembly of the capsule functional [2.7] and the measures integrated over the mesh.
//
// Phi(v) = int E(eps_dot(v)) dV + sum_i F_i U(s_i) + mu G(v) has three parts, each assembled by
// its own step: the elements' plastic dissipation (assemble_cell: B-bar strain rates, the
// material point's response, the consistent or secant tangent), the friction of the die contact
// nodes (assemble_friction) and the magnet cavity (assemble_cavity, with the segment pressures'
// deviations in assemble_segment_deviations). See capsule_solver.cc for what mu and G are.
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <cmath>

#include "fem_service/backends/dealii/capsule_solver_impl.h"

namespace mushy::fem::capsule {

namespace internal {
namespace {

constexpr unsigned kDofs = 8;  // per cell: 4 vertices x 2 velocity components

// D of eps_bar^2 = e^T D e for e = (xx, yy, zz or hoop, engineering shear) [2.7]:
// (2/3) eps'_ij eps'_ij + eps_v^2 / g.
std::array<double, 4> apply_d(const std::array<double, 4>& e, double g) {
  const double ev = e[0] + e[1] + e[2];
  std::array<double, 4> d{};
  for (int k = 0; k < 3; ++k) d[k] = (2.0 / 3.0) * (e[k] - ev / 3.0) + ev / g;
  d[3] = e[3] / 3.0;
  return d;
}

// B (rows xx, yy, zz/hoop, shear) per quadrature point with the mean dilatation (B-bar): the
// volumetric rows replaced by the cell's mean, and the weights dV of the points.
struct ElementB {
  double b[kQ][4][kDofs] = {};
  double dv[kQ] = {};
  double vol = 0.0;
};

ElementB element_b(const dealii::FEValues<2>& fev, const dealii::FESystem<2>& fe, bool axisymmetric,
                   double thickness) {
  ElementB eb;
  auto& b = eb.b;
  double bvol[kDofs] = {};
  for (unsigned q = 0; q < kQ; ++q) {
    const double r = fev.quadrature_point(q)[0];
    eb.dv[q] = fev.JxW(q) * (axisymmetric ? 2 * std::numbers::pi * r : thickness);
    eb.vol += eb.dv[q];
    for (unsigned i = 0; i < kDofs; ++i) {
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
      bvol[i] += (b[q][0][i] + b[q][1][i] + b[q][2][i]) * eb.dv[q];
    }
  }
  for (unsigned i = 0; i < kDofs; ++i) bvol[i] /= eb.vol;
  for (unsigned q = 0; q < kQ; ++q)
    for (unsigned i = 0; i < kDofs; ++i) {
      const double tr = b[q][0][i] + b[q][1][i] + b[q][2][i];
      for (int k = 0; k < 3; ++k) b[q][k][i] += (bvol[i] - tr) / 3.0;
    }
  return eb;
}

// The material point [2.7]: strain rate e = B v, D e, the effective rate, and the secant
// sigma_bar / eps_dot_bar (ratio) with the tangent's extra factor beta = (m - 1) / eps_dot^2 of
// (De)(De)^T (Newton only). Below the cut-off rate the material is linear-viscous.
struct MaterialPoint {
  std::array<double, 4> e{0, 0, 0, 0}, de{}, sigma{};
  double eq_rate = 0.0, rate2 = 0.0, ratio = 0.0, beta = 0.0;
};

MaterialPoint material_point(const double (&bq)[4][kDofs], const double (&vl)[kDofs],
                             const Material& mat, double strain, bool newton) {
  MaterialPoint p;
  for (unsigned k = 0; k < 4; ++k)
    for (unsigned i = 0; i < kDofs; ++i) p.e[k] += bq[k][i] * vl[i];
  p.de = apply_d(p.e, mat.compressibility);
  for (unsigned k = 0; k < 4; ++k) p.rate2 += p.e[k] * p.de[k];
  p.eq_rate = std::sqrt(std::max(p.rate2, 0.0));
  if (p.eq_rate > mat.cutoff_strain_rate) {
    p.ratio = flow_stress(mat, strain, p.eq_rate) / p.eq_rate;
    if (newton) p.beta = (mat.rate_exponent - 1.0) / p.rate2;
  } else {
    p.ratio = flow_stress(mat, strain, mat.cutoff_strain_rate) / mat.cutoff_strain_rate;
  }
  for (unsigned k = 0; k < 4; ++k) p.sigma[k] = p.ratio * p.de[k];
  return p;
}

// K_e += ratio (B^T D B + beta (B^T D e)(B^T D e)^T) dV at one quadrature point.
void add_tangent(const double (&bq)[4][kDofs], const MaterialPoint& p, double g, double dv,
                 dealii::FullMatrix<double>& ke) {
  double db[kDofs][4], deb[kDofs];
  for (unsigned j = 0; j < kDofs; ++j) {
    const std::array<double, 4> bj{bq[0][j], bq[1][j], bq[2][j], bq[3][j]};
    const auto d = apply_d(bj, g);
    deb[j] = 0.0;
    for (unsigned k = 0; k < 4; ++k) {
      db[j][k] = d[k];
      deb[j] += p.de[k] * bj[k];
    }
  }
  for (unsigned i = 0; i < kDofs; ++i)
    for (unsigned j = 0; j < kDofs; ++j) {
      double s = p.beta * deb[i] * deb[j];
      for (unsigned k = 0; k < 4; ++k) s += bq[k][i] * db[j][k];
      ke(i, j) += p.ratio * s * dv;
    }
}

}  // namespace

// What one cell's assembly reuses.
struct CellScratch {
  dealii::FEValues<2> fev;
  std::vector<global_dof_index> ldofs = std::vector<global_dof_index>(kDofs);
  dealii::FullMatrix<double> ke = dealii::FullMatrix<double>(kDofs, kDofs);
  dealii::Vector<double> re = dealii::Vector<double>(kDofs);
};

}  // namespace internal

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

  internal::CellScratch scratch{
      dealii::FEValues<2>(fe, quadrature,
                          dealii::update_values | dealii::update_gradients |
                              dealii::update_quadrature_points | dealii::update_JxW_values)};
  // The cells' mean flow stress at the nodes (volume-weighted): the friction factor's k.
  std::vector<double> node_sigma(tria.n_vertices(), 0.0), node_volume(tria.n_vertices(), 0.0);
  for (const auto& cell : dof.active_cell_iterators()) {
    scratch.fev.reinit(cell);
    cell->get_dof_indices(scratch.ldofs);
    assemble_cell(cell, scratch, mode, node_sigma, node_volume);
  }
  for (std::size_t i = 0; i < node_sigma.size(); ++i)
    if (node_volume[i] > 0.0) node_k[i] = node_sigma[i] / node_volume[i] / std::sqrt(3.0);

  assemble_friction(mode);
  assemble_cavity(dt, load, want_matrix);
  assembly_seconds += internal::seconds_since(t0);
}

// One cell's plastic dissipation: its residual (and matrix) into the global system, its strain
// rates and mean stress for output, its mean flow stress for the nodes' friction factor.
template <class Cell, class Scratch>
void CapsuleSolver::Impl::assemble_cell(const Cell& cell, Scratch& scratch, Mode mode,
                                        std::vector<double>& node_sigma,
                                        std::vector<double>& node_volume) {
  using internal::kDofs, internal::kQ;
  const bool want_matrix = mode != Mode::kResidual;
  const auto& ldofs = scratch.ldofs;
  auto& ke = scratch.ke;
  auto& re = scratch.re;
  const unsigned c = cell->active_cell_index();
  double vl[kDofs];
  for (unsigned i = 0; i < kDofs; ++i) vl[i] = v(ldofs[i]);
  const internal::ElementB eb =
      internal::element_b(scratch.fev, fe, axisymmetric, weight_thickness);
  ke = 0.0;
  re = 0.0;
  std::array<double, 4> mean_stress{0, 0, 0, 0};
  double mean_sigma = 0.0;
  for (unsigned q = 0; q < kQ; ++q) {
    const double dv = eb.dv[q];
    const internal::MaterialPoint p = internal::material_point(
        eb.b[q], vl, prm.material, strain[c * kQ + q], mode == Mode::kNewton);
    rate[c * kQ + q] = p.eq_rate;
    for (unsigned k = 0; k < 4; ++k) {
      plastic_power += p.sigma[k] * p.e[k] * dv;
      mean_stress[k] += p.sigma[k] * dv;
    }
    mean_sigma += p.ratio * p.eq_rate * dv;
    for (unsigned i = 0; i < kDofs; ++i) {
      double s = 0.0;
      for (unsigned k = 0; k < 4; ++k) s += eb.b[q][k][i] * p.sigma[k];
      re(i) += s * dv;
    }
    if (want_matrix) internal::add_tangent(eb.b[q], p, prm.material.compressibility, dv, ke);
  }
  for (unsigned k = 0; k < 4; ++k) cell_stress[c][k] = mean_stress[k] / eb.vol;
  for (unsigned k = 0; k < 4; ++k) {
    node_sigma[cell->vertex_index(k)] += mean_sigma;
    node_volume[cell->vertex_index(k)] += eb.vol;
  }
  if (want_matrix)
    zero_constraints.distribute_local_to_global(ke, re, ldofs, matrix, residual);
  else
    zero_constraints.distribute_local_to_global(re, ldofs, residual);
  for (unsigned i = 0; i < kDofs; ++i) residual_full(ldofs[i]) += re(i);
}

// Friction on the die faces: F U(s) in the functional, F phi t in R, its stiffness t t^T in K
// (die_contact.h). The die's normal force on each contact node is read off the elements'
// reactions first (the Coulomb law needs it, release needs its sign).
void CapsuleSolver::Impl::assemble_friction(Mode mode) {
  const bool want_matrix = mode != Mode::kResidual;
  for (std::size_t i = 0; i < vdofs.size(); ++i) {
    node_friction[i] = 0.0;
    if (contact[i] == internal::kNoDie) continue;
    const auto n = dies.normal(contact[i]);
    node_normal[i] = residual_full(vdofs[i][1]) / n[1];
    const internal::NodeFriction f =
        internal::node_friction(prm, dies, contact[i], node_k[i], node_area[i], node_normal[i],
                                {v(vdofs[i][0]), v(vdofs[i][1])}, mode == Mode::kSecant);
    if (f.force == 0.0) continue;
    const auto& tg = f.tangent;
    friction_power += f.force * f.phi * f.slip;
    node_friction[i] = f.force * f.phi;
    const std::vector<global_dof_index> d{vdofs[i][0], vdofs[i][1]};
    dealii::Vector<double> rf(2);
    dealii::FullMatrix<double> kf(2, 2);
    for (unsigned a = 0; a < 2; ++a) {
      rf(a) = f.force * f.phi * tg[a];
      residual_full(d[a]) += rf(a);
      for (unsigned bb = 0; bb < 2; ++bb) kf(a, bb) = f.stiffness * tg[a] * tg[bb];
    }
    if (want_matrix)
      zero_constraints.distribute_local_to_global(kf, rf, d, matrix, residual);
    else
      zero_constraints.distribute_local_to_global(rf, d, residual);
  }
}

// The magnet cavity: G, its gradient, and mu (G, grad G, dt Hessian) in R and K
// (cavity_constraint.h). mu is the multiplier lambda, or -p for a prescribed pressure p.
void CapsuleSolver::Impl::assemble_cavity(double dt, const internal::CavityLoad& load,
                                          bool want_matrix) {
  g_value = 0.0;
  if (!has_cavity()) return;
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

// The cavity wall's edges with their segment's pressure deviation d: -d S_e / dt in the
// functional, so -d grad S_e in R and -d dt Hess S_e in K (S_e depends on v through the end
// positions x + v dt).
void CapsuleSolver::Impl::assemble_segment_deviations(double dt,
                                                      const std::vector<double>& deviation,
                                                      bool want_matrix) {
  const auto start = chain_points(0.0), end = chain_points(dt);
  const auto segment = internal::edge_segments(chain, reported);
  dealii::FullMatrix<double> ke(4, 4);
  dealii::Vector<double> re(4);
  for (std::size_t e = 0; e + 1 < chain.size(); ++e) {
    const double mu = -deviation[segment[e]];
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

// ------------------------------------------------------------------------------ measures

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

// The quadrature points of every cell, cell by cell (where a transferred field is wanted).
std::vector<Vec2> CapsuleSolver::Impl::quadrature_points() const {
  dealii::FEValues<2> fev(fe, quadrature, dealii::update_quadrature_points);
  std::vector<Vec2> qp(tria.n_active_cells() * internal::kQ);
  for (const auto& cell : tria.active_cell_iterators()) {
    fev.reinit(cell);
    for (unsigned q = 0; q < internal::kQ; ++q) {
      const dealii::Point<2> p = fev.quadrature_point(q);
      qp[cell->active_cell_index() * internal::kQ + q] = {p[0], p[1]};
    }
  }
  return qp;
}

// The smallest interior angle over all cells' corners.
double CapsuleSolver::Impl::min_corner_angle() const {
  double lo = std::numbers::pi;
  const auto& x = tria.get_vertices();
  for (const auto& c : topology.cells) {
    const std::array<unsigned, 4> ring{c[0], c[1], c[3], c[2]};  // counter-clockwise
    for (int k = 0; k < 4; ++k) {
      const dealii::Point<2> p = x[ring[k]], a = x[ring[(k + 1) % 4]], b = x[ring[(k + 3) % 4]];
      const dealii::Tensor<1, 2> u = a - p, w = b - p;
      lo = std::min(lo, std::acos(std::clamp(u * w / (u.norm() * w.norm()), -1.0, 1.0)));
    }
  }
  return lo;
}

// The mean normal stress of the cells along the cavity wall, weighted by the wall's area.
double CapsuleSolver::Impl::cavity_wall_normal_stress() const {
  using Point = dealii::Point<2>;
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

}  // namespace mushy::fem::capsule
