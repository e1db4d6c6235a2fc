#pragma once
// What reads the same between the contract and both engines: the setup's parameters that the 2D
// and 3D engines name alike, and the packing, timings and liquid-cell parts of the replies.
// Templates on the engines' structs, which share the member names (EngineParams /
// Engine3DParams, PackingResult / PackingResult3D, LiquidCells2D / 3D).
#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "dem_service/common/increment_stats.h"
#include "dem_service/common/liquid_flow.h"
#include "dem_service/common/measures.h"
#include "dem_service/common/timings.h"
#include "dem_service/liquid/cells/cell_pressure.h"
#include "mushy/v1/mushy.pb.h"
#include "proto/enum_names.h"

namespace mushy::dem {

// liquid.flow as sent, checked against the scene: cavity needs a capsule's cavity (a billet has
// none), cells needs liquid cells (liquid.model = cells or cells-volume).
inline LiquidFlow liquid_flow(const v1::LiquidParams& l, bool capsule, bool cells) {
  switch (l.flow()) {
    case v1::LIQUID_FLOW_AUTO:
      return LiquidFlow::kAuto;
    case v1::LIQUID_FLOW_AT_REST:
      return LiquidFlow::kAtRest;
    case v1::LIQUID_FLOW_CAVITY:
      if (!capsule)
        throw std::invalid_argument(
            "liquid.flow = cavity needs a capsule's cavity, and a billet (run.mode = none) has "
            "none: use cells (the liquid moving with the liquid cells, the billet's default "
            "under auto) or at-rest");
      return LiquidFlow::kCavity;
    case v1::LIQUID_FLOW_CELLS:
      if (!cells)
        throw std::invalid_argument(
            "liquid.flow = cells needs liquid cells (liquid.model = cells or cells-volume): use "
            "auto, cavity (a capsule) or at-rest");
      return LiquidFlow::kCells;
    default:
      contract::require_key_value(l.flow(), "liquid.flow");  // throws
      return LiquidFlow::kAuto;
  }
}

// The grains, the contact laws, the time step and the packing's bounds.
template <class Params>
void common_params_from(const v1::DemSetup& s, Params& p) {
  p.seed = s.seed();
  p.threads = s.threads();  // 0: the cores this service may use
  const auto& g = s.grains();
  p.count = g.count();
  p.solid_fraction = g.solid_fraction();
  p.aspect_ratio = g.aspect_ratio();
  p.density = g.density();
  const auto& c = s.contact();
  // The registries' names are the contract's value names (proto/enum_names.h).
  p.normal_law = contract::require_key_value(c.normal_law(), "contact.normal_law");
  p.tangential_law = contract::require_key_value(c.tangential_law(), "contact.tangential_law");
  p.laws = {c.normal_stiffness(), c.tangential_stiffness(), c.normal_damping_ratio(),
            c.tangential_damping_ratio()};
  p.friction = c.friction();
  p.wall_friction = c.wall_friction();
  const auto& t = s.time();
  p.safety = t.safety();
  if (t.has_time_step()) p.time_step = t.time_step();
  p.mass_scaling = t.mass_scaling();
  p.neighbour_skin = t.neighbour_skin();
  p.max_overlap = t.max_overlap();
  const auto& k = s.packing();
  p.packing_max_steps = k.max_steps();
  p.packing_force_tolerance = k.force_tolerance();
  p.packing_initial_scale = k.initial_scale();
  p.packing_stages = k.growth_stages();
  p.quench_interval = k.quench_interval();
}

// contact.method as the engine's enum.
template <class Method>
Method pair_method_from(v1::ContactMethod m, Method common_normal, Method perram_wertheim) {
  switch (m) {
    case v1::CONTACT_METHOD_COMMON_NORMAL:
      return common_normal;
    case v1::CONTACT_METHOD_PERRAM_WERTHEIM:
      return perram_wertheim;
    default:
      throw std::invalid_argument("contact.method must be common-normal or perram-wertheim");
  }
}

template <class Packing>
void fill_packing(const Packing& r, v1::PackingReport* k) {
  k->set_steps(r.steps);
  k->set_wall_time(r.wall_time);
  k->set_max_overlap(r.max_overlap);
  k->set_mean_overlap(r.mean_overlap);
  k->set_residual_force(r.residual_force);
  k->set_solid_fraction(r.solid_fraction);
  k->set_alignment(r.alignment);
  k->set_converged(r.converged);
  k->set_grain_minor_semi_axis(r.minor_semi_axis);
  k->set_time_step(r.time_step);
  k->set_critical_time_step(r.critical_time_step);
}

inline void fill_timings(const Timings& s, v1::DemTimings* t) {
  t->set_neighbour(s.neighbour);
  t->set_contact(s.contact);
  t->set_liquid(s.liquid);
  t->set_integrate(s.integrate);
  t->set_total(s.total);
}

// The part of a DemReport every scene fills alike: the increment, the grains' state and
// the engine's counters. `at` is the interface the increment ended on, `time` the DEM's clock.
inline void fill_grains_report(const IncrementStats& s, const Measures& m,
                               const v1::InterfaceState& at, double time, v1::DemReport& r) {
  r.set_increment(at.increment());
  r.set_time(time);
  r.set_reduction(at.reduction());
  r.set_steps(s.steps);
  r.set_time_step(s.time_step);
  r.set_alignment(m.alignment);  // [4.26]
  r.set_kinetic_energy(m.kinetic_energy);
  r.set_elastic_energy(m.elastic_energy);
  r.set_energy_ratio(m.elastic_energy > 0.0 ? m.kinetic_energy / m.elastic_energy
                                            : std::numeric_limits<double>::quiet_NaN());
  r.set_contacts(m.contacts);
  r.set_wall_contacts(m.wall_contacts);
  r.set_max_overlap(std::max(s.max_overlap, m.max_overlap));
  r.set_mean_overlap(m.mean_overlap);
  // Every geometry failure counts: the pair method's, its fallback's and the walls'.
  r.set_contact_failures(s.geometry.all_failures());
  r.set_contact_evaluations(s.geometry.evaluations);
  r.set_drag_guard_hits(s.drag_guard_hits);
  fill_timings(s.timings, r.mutable_timings());
  r.set_solid_fraction(m.solid_fraction);
}

// Counts, volumes (× scale: a 2D slice's thickness, 1 in 3D) and the size-weighted mean and
// the peak of the interior cells' pressures; rebuilds and times as given.
template <class Cells>
void fill_liquid_report(const Cells& cells, double scale, std::uint64_t rebuilds,
                        double triangulation_s, double pressure_s, v1::LiquidReport* l) {
  const auto& t = cells.totals();
  const auto& mesh = cells.cells();
  l->set_cells(static_cast<std::uint32_t>(t.cells));
  l->set_active(static_cast<std::uint32_t>(t.active()));
  l->set_free_surface(static_cast<std::uint32_t>(t.free_surface));
  l->set_liquid_volume(t.liquid_volume * scale);
  l->set_billet_volume(t.billet_volume * scale);
  double sum = 0.0, size = 0.0, peak = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < mesh.size(); ++c) {
    if (mesh.status[c] != liquid::CellStatus::kInterior) continue;
    sum += mesh.pressure[c] * mesh.shape[c].size;
    size += mesh.shape[c].size;
    peak = std::max(peak, mesh.pressure[c]);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  l->set_mean_pressure(size > 0.0 ? sum / size : nan);
  l->set_max_pressure(size > 0.0 ? peak : nan);
  l->set_rebuilds(rebuilds);
  l->set_triangulation_time(triangulation_s);
  l->set_pressure_time(pressure_s);
}

}  // namespace mushy::dem
