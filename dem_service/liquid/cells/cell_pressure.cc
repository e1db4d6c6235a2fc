#include "dem_service/liquid/cells/cell_pressure.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "dem_service/liquid/cells/flow_laws.h"
#include "dem_service/liquid/cells/pressure_exchange.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem::liquid {
namespace {

double flow_pressure(const LiquidParameters& p, Vec2 x, Vec2 c, double r, Vec2 v,
                     std::uint64_t* hits) {
  return oseen_pressure_2d(p, x, c, r, v, hits);  // [5.1]
}
double flow_pressure(const LiquidParameters& p, Vec3 x, Vec3 c, double r, Vec3 v, std::uint64_t*) {
  return stokes_pressure_3d(p, x, c, r, v);  // [6.1]
}
Vec2 drag(const LiquidParameters& p, double r, Vec2 v, std::uint64_t* hits) {
  return drag_force_2d(p, r, v, hits);  // [5.5]
}
Vec3 drag(const LiquidParameters& p, double r, Vec3 v, std::uint64_t*) {
  return drag_force_3d(p, r, v);  // [6.5]
}

}  // namespace

template <class Vec, int N>
void CellPressureModel<Vec, N>::classify(CellMesh<Vec, N>& mesh, const LiquidParameters& p,
                                         double alpha_radius, LiquidTotals& totals) {
  const std::size_t n = mesh.size();
  const bool alpha = p.free_surface == FreeSurfaceMethod::kAlphaShape;
  std::vector<char> removed(n), exterior(n, 0);
  std::deque<int> queue;
  for (std::size_t c = 0; c < n; ++c) {
    const auto& s = mesh.shape[c];
    removed[c] = s.degenerate || (alpha && s.circumradius > alpha_radius);
    if (!removed[c]) continue;
    for (int j = 0; j < N; ++j) {
      if (mesh.neighbours[c][j] < 0) {
        exterior[c] = 1;
        queue.push_back(static_cast<int>(c));
        break;
      }
    }
  }
  while (!queue.empty()) {  // flood fill from outside through removed cells
    const int c = queue.front();
    queue.pop_front();
    for (int j = 0; j < N; ++j) {
      const int k = mesh.neighbours[c][j];
      if (k >= 0 && removed[k] && !exterior[k]) {
        exterior[k] = 1;
        queue.push_back(k);
      }
    }
  }
  mesh.status.resize(n);
  totals = LiquidTotals{};
  totals.cells = n;
  for (std::size_t c = 0; c < n; ++c) {
    CellStatus s;
    if (removed[c]) {
      s = exterior[c] ? CellStatus::kExterior : CellStatus::kHole;
    } else {
      s = CellStatus::kInterior;
      for (int j = 0; j < N; ++j) {
        const int k = mesh.neighbours[c][j];
        if (k < 0 || exterior[k]) s = CellStatus::kFreeSurface;
      }
    }
    mesh.status[c] = s;
    switch (s) {
      case CellStatus::kInterior:
        ++totals.interior;
        break;
      case CellStatus::kFreeSurface:
        ++totals.free_surface;
        break;
      case CellStatus::kHole:
        ++totals.holes;
        break;
      case CellStatus::kExterior:
        ++totals.exterior;
        break;
    }
  }
}

template <class Vec, int N>
int CellPressureModel<Vec, N>::find_previous(const Key& key, int hint, bool search_by_key) {
  if (hint >= 0 && static_cast<std::size_t>(hint) < prev_key_.size() && prev_key_[hint] == key)
    return hint;
  if (!search_by_key || prev_key_.empty()) return -1;
  if (!index_built_) {
    prev_index_.clear();
    prev_index_.reserve(prev_key_.size());
    for (std::size_t i = 0; i < prev_key_.size(); ++i)
      prev_index_.emplace(prev_key_[i], static_cast<int>(i));
    index_built_ = true;
  }
  const auto it = prev_index_.find(key);
  return it == prev_index_.end() ? -1 : it->second;
}

// A different grain set: no cell or grain state carries over.
template <class Vec, int N>
void CellPressureModel<Vec, N>::start_grain_set(std::size_t grains) {
  reset();
  grain_flow_.assign(grains, 0.0);
  grain_strain_.assign(grains, 0.0);
  grain_flow_n_.assign(grains, 0);
  grain_strain_n_.assign(grains, 0);
}

// Step 1: each cell's key, shape and held flag; a cell known from the previous update keeps its
// flow pressure and reference, a new one takes its grains' (take_grains_state).
template <class Vec, int N>
void CellPressureModel<Vec, N>::carry_state_over(const CellMesh<Vec, N>& mesh, double p_atm,
                                                 bool search_by_key) {
  const std::size_t n = mesh.size();
  key_.resize(n);
  flow_.resize(n);
  ref_.resize(n);
  held_.resize(n);
  size_.resize(n);
  open_.resize(n);
  masked_.resize(n);
  increment_.assign(n, 0.0);
  fresh_.assign(n, 0);
  used_.assign(prev_ref_.size(), 0);
  for (std::size_t c = 0; c < n; ++c) {
    Key key = mesh.vertices[c];
    std::sort(key.begin(), key.end());
    key_[c] = key;
    const auto& s = mesh.shape[c];
    size_[c] = s.size;
    open_[c] = s.open;
    held_[c] = mesh.status[c] != CellStatus::kInterior;
    for (int j = 0; j < N; ++j) {
      const int k = mesh.neighbours[c][j];
      masked_[c][j] = (k >= 0 && is_active(mesh.status[k])) ? k : -1;
    }
    const int prev = find_previous(key, mesh.previous[c], search_by_key);
    if (prev >= 0 && prev_ref_[prev] > 0.0) {
      flow_[c] = prev_flow_[prev];
      ref_[c] = prev_ref_[prev];
      if (is_active(mesh.status[c])) used_[prev] = 1;
    } else {
      fresh_[c] = is_active(mesh.status[c]) ? 1 : 0;
      take_grains_state(mesh, c, p_atm);
    }
    if (held_[c]) flow_[c] = p_atm;
  }
}

// A new cell: the mean of its vertex grains' previous flow pressure and volumetric strain.
template <class Vec, int N>
void CellPressureModel<Vec, N>::take_grains_state(const CellMesh<Vec, N>& mesh, std::size_t c,
                                                  double p_atm) {
  double flow = 0.0, strain = 0.0;
  int nf = 0, ns = 0;
  for (int g : mesh.vertices[c]) {
    if (grain_flow_n_[g] > 0) {
      flow += grain_flow_[g];
      ++nf;
    }
    if (grain_strain_n_[g] > 0) {
      strain += grain_strain_[g];
      ++ns;
    }
  }
  flow_[c] = nf > 0 ? flow / nf : p_atm;
  strain = ns > 0 ? std::max(strain / ns, -0.95) : 0.0;
  ref_[c] = mesh.shape[c].liquid / (1.0 + strain);
}

// The reference released by the cells that are gone (or no longer liquid) goes to the new
// liquid cells, in proportion to their liquid volume: Σ V_ref is conserved.
template <class Vec, int N>
void CellPressureModel<Vec, N>::share_released_reference(const CellMesh<Vec, N>& mesh,
                                                         const LiquidParameters& p) {
  if (p.reference_carry != ReferenceCarry::kConserveTotal || prev_ref_.empty()) return;
  const std::size_t n = mesh.size();
  double released = 0.0, fresh_liquid = 0.0;
  for (std::size_t i = 0; i < prev_ref_.size(); ++i)
    if (!used_[i]) released += prev_ref_[i];
  for (std::size_t c = 0; c < n; ++c)
    if (fresh_[c]) fresh_liquid += mesh.shape[c].liquid;
  if (released > 0.0 && fresh_liquid > 0.0) {
    const double ratio = released / fresh_liquid;
    for (std::size_t c = 0; c < n; ++c)
      if (fresh_[c]) ref_[c] = ratio * mesh.shape[c].liquid;
  }
}

// A nearly full cell's liquid would make the bulk term singular (and stiffer than any
// time step): its reference is floored at a fraction of the cell.
template <class Vec, int N>
void CellPressureModel<Vec, N>::floor_references(const CellMesh<Vec, N>& mesh,
                                                 const LiquidParameters& p, LiquidTotals& totals) {
  totals.new_reference_cells = 0;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    const double floor = p.min_reference_fraction * mesh.shape[c].size;
    if (ref_[c] <= floor) ref_[c] = std::max(mesh.shape[c].liquid, floor);
    totals.new_reference_cells += fresh_[c];
  }
}

// Step 2: [5.1]/[6.1] from each moving grain at the centroids of the interior cells around it.
template <class Vec, int N>
void CellPressureModel<Vec, N>::flow_increments(
    const CellMesh<Vec, N>& mesh, std::span<const Vec> centres, std::span<const double> radii,
    std::span<const Vec> velocities, const LiquidParameters& p, std::uint64_t* guard_hits) {
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (held_[c]) continue;
    double sum = 0.0;
    for (int g : mesh.vertices[c])
      sum +=
          flow_pressure(p, mesh.shape[c].centroid, centres[g], radii[g], velocities[g], guard_hits);
    increment_[c] = sum;
  }
}

// Step 3: the thesis's update Φ, the increments added before or after the exchange [5.2,
// 5.3]/[6.2, 6.3]. Per unit time (pressure_time = t_ref > 0) it is the explicit Euler step of
// dP/dt = (Φ(P) − P) / t_ref: P += θ (Φ(P) − P), θ = dt / t_ref, in sub-steps of θ <= 1 (Φ
// averages, so larger fractions would overshoot). θ = 1 is the thesis's step exactly.
template <class Vec, int N>
void CellPressureModel<Vec, N>::exchange_between_cells(const LiquidParameters& p, double dt) {
  const auto add = [&] {
    for (std::size_t c = 0; c < flow_.size(); ++c) flow_[c] += increment_[c];
  };
  const auto thesis_step = [&] {
    if (p.exchange_order == ExchangeOrder::kAddThenExchange) add();
    exchange_pressure<N>(masked_, open_, size_, held_, flow_, p.exchange_sweeps, scratch_);
    if (p.exchange_order == ExchangeOrder::kExchangeThenAdd) add();
  };
  const double theta = p.pressure_time > 0.0 ? dt / p.pressure_time : 1.0;
  if (theta == 1.0) {
    thesis_step();
    return;
  }
  const auto substeps = static_cast<std::size_t>(std::max(1.0, std::ceil(theta - 1e-9)));
  const double fraction = theta / static_cast<double>(substeps);
  for (std::size_t k = 0; k < substeps; ++k) {
    start_.assign(flow_.begin(), flow_.end());
    thesis_step();
    for (std::size_t c = 0; c < flow_.size(); ++c)
      flow_[c] = start_[c] + fraction * (flow_[c] - start_[c]);
  }
}

// Step 4: each cell's strain, solid fraction and pressure, plus the bulk response with volume
// constancy; the liquid, billet and reference totals.
template <class Vec, int N>
void CellPressureModel<Vec, N>::cell_pressures(CellMesh<Vec, N>& mesh, const LiquidParameters& p,
                                               LiquidTotals& totals) const {
  const std::size_t n = mesh.size();
  const double p_atm = p.atmospheric_pressure;
  const bool bulk = p.model == PressureModel::kVolumeConstancy;
  mesh.pressure.resize(n);
  mesh.solid_fraction.resize(n);
  mesh.volume_strain.resize(n);
  totals.liquid_volume = totals.billet_volume = totals.reference_volume = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const auto& s = mesh.shape[c];
    const bool active = is_active(mesh.status[c]);
    const double strain = active ? (s.liquid - ref_[c]) / ref_[c] : 0.0;
    mesh.volume_strain[c] = strain;
    mesh.solid_fraction[c] = s.size > 0.0 ? 1.0 - s.liquid / s.size : 1.0;
    const bool bulk_here =
        bulk &&
        (!held_[c] || (p.bulk_on_free_surface && mesh.status[c] == CellStatus::kFreeSurface));
    mesh.pressure[c] = (held_[c] ? p_atm : flow_[c]) - (bulk_here ? p.bulk_modulus * strain : 0.0);
    if (active) {
      totals.liquid_volume += s.liquid;
      totals.billet_volume += s.size;
      totals.reference_volume += ref_[c];
    }
  }
}

// The billet-wide term: one pressure for every active cell from the change of all their
// liquid, against the liquid of the first update (not carried by cells: nothing to forgive);
// then the cavitation bound.
template <class Vec, int N>
void CellPressureModel<Vec, N>::billet_pressure(CellMesh<Vec, N>& mesh, const LiquidParameters& p,
                                                LiquidTotals& totals) {
  const bool bulk = p.model == PressureModel::kVolumeConstancy;
  if (liquid0_ < 0.0) liquid0_ = totals.liquid_volume;
  totals.liquid_volume0 = liquid0_;
  totals.global_pressure = 0.0;
  if (bulk && p.global_bulk_modulus > 0.0 && liquid0_ > 0.0)
    totals.global_pressure = -p.global_bulk_modulus * (totals.liquid_volume - liquid0_) / liquid0_;
  totals.cavitated = 0;
  const double p_min = p.atmospheric_pressure - p.cavitation_pressure;
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (!is_active(mesh.status[c])) continue;
    mesh.pressure[c] += totals.global_pressure;
    if (mesh.pressure[c] < p_min) {
      mesh.pressure[c] = p_min;
      ++totals.cavitated;
    }
  }
}

// Step 5: per cell, and per grain for cells that will be new next time.
template <class Vec, int N>
void CellPressureModel<Vec, N>::remember(const CellMesh<Vec, N>& mesh, std::size_t grains) {
  const std::size_t n = mesh.size();
  prev_key_.swap(key_);
  prev_flow_.assign(flow_.begin(), flow_.end());
  prev_ref_.resize(n);
  index_built_ = false;
  std::fill(grain_flow_.begin(), grain_flow_.end(), 0.0);
  std::fill(grain_strain_.begin(), grain_strain_.end(), 0.0);
  std::fill(grain_flow_n_.begin(), grain_flow_n_.end(), 0);
  std::fill(grain_strain_n_.begin(), grain_strain_n_.end(), 0);
  for (std::size_t c = 0; c < n; ++c) {
    const bool active = is_active(mesh.status[c]);
    prev_ref_[c] = active ? ref_[c] : 0.0;
    for (int g : mesh.vertices[c]) {
      if (active) {
        grain_strain_[g] += mesh.volume_strain[c];
        ++grain_strain_n_[g];
      }
      if (!held_[c]) {
        grain_flow_[g] += flow_[c];
        ++grain_flow_n_[g];
      }
    }
  }
  for (std::size_t g = 0; g < grains; ++g) {
    if (grain_flow_n_[g] > 0) grain_flow_[g] /= grain_flow_n_[g];
    if (grain_strain_n_[g] > 0) grain_strain_[g] /= grain_strain_n_[g];
  }
}

template <class Vec, int N>
void CellPressureModel<Vec, N>::advance(CellMesh<Vec, N>& mesh, std::span<const Vec> centres,
                                        std::span<const double> radii,
                                        std::span<const Vec> velocities, double dt,
                                        const LiquidParameters& p, bool search_by_key,
                                        LiquidTotals& totals, std::uint64_t* guard_hits) {
  const std::size_t grains = centres.size();
  if (grain_flow_n_.size() != grains) start_grain_set(grains);
  // 1. Carry the state over; new liquid cells share the reference released by the cells that
  // are gone, and every reference is floored.
  carry_state_over(mesh, p.atmospheric_pressure, search_by_key);
  share_released_reference(mesh, p);
  floor_references(mesh, p, totals);
  // 2. [5.1]/[6.1] from each moving grain at the centroids of the interior cells around it.
  flow_increments(mesh, centres, radii, velocities, p, guard_hits);
  // 3. Exchange [5.2, 5.3]/[6.2, 6.3] in the chosen order.
  exchange_between_cells(p, dt);
  // 4. Total pressure: plus the bulk response with volume constancy, then the billet-wide term
  // and the cavitation bound; outputs and totals.
  cell_pressures(mesh, p, totals);
  billet_pressure(mesh, p, totals);
  // 5. Remember: per cell, and per grain for cells that will be new next time.
  remember(mesh, grains);
}

template <class Vec, int N>
void CellPressureModel<Vec, N>::loads(const CellMesh<Vec, N>& mesh, std::span<const double> radii,
                                      std::span<const Vec> velocities, const LiquidParameters& p,
                                      GrainLoads<Vec>& out, std::uint64_t* guard_hits) {
  const std::size_t grains = radii.size();
  out.pressure_force.assign(grains, Vec{});
  out.drag_force.resize(grains);
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (!is_active(mesh.status[c])) continue;
    const double gauge = mesh.pressure[c] - p.atmospheric_pressure;
    if (gauge == 0.0) continue;
    for (int j = 0; j < N; ++j)
      out.pressure_force[mesh.vertices[c][j]] += mesh.shape[c].unit_force[j] * gauge;
  }
  for (std::size_t g = 0; g < grains; ++g)
    out.drag_force[g] = drag(p, radii[g], velocities[g], guard_hits);
}

template <class Vec, int N>
void CellPressureModel<Vec, N>::reset() {
  prev_key_.clear();
  prev_flow_.clear();
  prev_ref_.clear();
  prev_index_.clear();
  index_built_ = false;
  grain_flow_.clear();
  grain_strain_.clear();
  grain_flow_n_.clear();
  grain_strain_n_.clear();
  liquid0_ = -1.0;
}

template <class Vec, int N>
void CellPressureModel<Vec, N>::write(StateWriter& w) const {
  std::vector<int> keys;
  keys.reserve(prev_key_.size() * N);
  for (const Key& k : prev_key_) keys.insert(keys.end(), k.begin(), k.end());
  w.put_ints(keys);
  w.put_doubles(prev_flow_);
  w.put_doubles(prev_ref_);
  w.put_doubles(grain_flow_);
  w.put_doubles(grain_strain_);
  w.put_ints(grain_flow_n_);
  w.put_ints(grain_strain_n_);
  w.put_f64(liquid0_);
}

template <class Vec, int N>
void CellPressureModel<Vec, N>::read(StateReader& r) {
  const std::vector<int> keys = r.get_ints("cells.previous_keys");
  if (keys.size() % N != 0) r.fail("cells.previous_keys: not a whole number of cells");
  const std::size_t cells = keys.size() / N;
  std::vector<double> flow = r.get_doubles("cells.previous_flow", cells),
                      ref = r.get_doubles("cells.previous_reference", cells),
                      grain_flow = r.get_doubles("cells.grain_flow"),
                      grain_strain = r.get_doubles("cells.grain_strain", grain_flow.size());
  std::vector<int> flow_n = r.get_ints("cells.grain_flow_count", grain_flow.size()),
                   strain_n = r.get_ints("cells.grain_strain_count", grain_flow.size());
  const double liquid0 = r.get_f64("cells.liquid_volume0");
  prev_key_.resize(cells);
  for (std::size_t c = 0; c < cells; ++c)
    std::copy_n(keys.begin() + static_cast<std::ptrdiff_t>(c * N), N, prev_key_[c].begin());
  prev_flow_ = std::move(flow);
  prev_ref_ = std::move(ref);
  grain_flow_ = std::move(grain_flow);
  grain_strain_ = std::move(grain_strain);
  grain_flow_n_ = std::move(flow_n);
  grain_strain_n_ = std::move(strain_n);
  prev_index_.clear();
  index_built_ = false;
  liquid0_ = liquid0;
}

template class CellPressureModel<Vec2, 3>;
template class CellPressureModel<Vec3, 4>;

}  // namespace mushy::dem::liquid
