// The exchanged messages of coupling_bench (see coupling_exchanges.h).
#include "bench/coupling_exchanges.h"

#include <map>
#include <stdexcept>

#include "fem_service/backends/kinematic/kinematic_backend.h"
#include "proto/wire/protocol.h"

namespace mushy::bench {

// The default case's FemSetup (SI units), as orchestrator/setup builds it.
v1::FemSetup default_fem_setup(std::uint32_t increments) {
  v1::FemSetup s;
  s.set_backend("kinematic");
  auto* g = s.mutable_geometry();
  g->set_dimension(v1::DIMENSION_PLANE_STRAIN);
  g->set_magnet_width(0.01);
  g->set_magnet_height(0.01);
  g->set_thickness(0.001);
  auto* st = s.mutable_stroke();
  st->set_final_reduction(0.5);
  st->set_die_speed(0.001);
  st->set_increments(increments);
  s.mutable_kinematic()->set_barrelling(0.0);
  s.mutable_kinematic()->set_nodes_per_side(16);
  return s;
}

void stamp(v1::Envelope& e, v1::Role sender) {
  e.set_protocol_version(wire::kProtocolVersion);
  e.set_sequence(kSequence);
  e.set_sender(sender);
}

namespace {

// The interface of increment kIncrement as the kinematic backend reports it: 4 x 16 nodes.
v1::InterfaceState default_interface() {
  fem::KinematicBackend backend;
  backend.setup(default_fem_setup(kIncrements));
  return backend.state_at(kIncrement,
                          0.5 * static_cast<double>(kIncrement) / static_cast<double>(kIncrements));
}

v1::Envelope fem_advance_request() {
  v1::Envelope e;
  e.mutable_fem_advance()->set_increment(kIncrement);
  e.mutable_fem_advance()->set_want_mesh(false);  // frames at 0/25/50 %: mostly false
  stamp(e, v1::ROLE_ORCHESTRATOR);
  return e;
}

v1::Envelope interface_state_reply() {
  v1::Envelope e;
  *e.mutable_interface_state() = default_interface();
  stamp(e, v1::ROLE_FEM);
  return e;
}

v1::Envelope dem_advance_request() {
  v1::Envelope e;
  auto* a = e.mutable_dem_advance();
  a->set_increment(kIncrement);
  *a->mutable_target() = default_interface();
  a->set_want_frame(false);
  stamp(e, v1::ROLE_ORCHESTRATOR);
  return e;
}

// A DemReport with every field DemService::report() sets for the default case (drag liquid
// model: no liquid report, no cavity pressure; no frame), at plausible magnitudes so that the
// varints have their real lengths. Zero fields are not encoded, as in the service's reply.
v1::Envelope dem_report_reply() {
  v1::Envelope e;
  auto* r = e.mutable_dem_report();
  r->set_increment(kIncrement);
  r->set_time(2.5);
  r->set_reduction(0.25);
  r->set_steps(10437);
  r->set_time_step(4.79e-5);
  r->set_alignment(0.3127);
  r->set_crop_loss(0.1183);
  r->set_alignment_cropped(0.3311);
  for (double v : {-6.1e-3, 2.1e-4, 6.1e-3, 7.3e-3}) r->add_crop_rectangle(v);
  auto* d = r->mutable_distribution();
  d->set_nx(4);
  d->set_ny(4);
  for (int c = 0; c < 16; ++c) {
    d->add_alignment(0.25 + 0.01 * c);
    d->add_count(static_cast<std::uint32_t>(27 + c % 7));
  }
  d->set_x0(-6.6e-3);
  d->set_y0(1.3e-5);
  d->set_x1(6.6e-3);
  d->set_y1(7.49e-3);
  r->set_mean_interface_pressure(1.23e6);
  // One pressure per interface segment (64), as DemService::report() adds them.
  for (int k = 0; k < 64; ++k) r->add_segment_pressure(1.23e6 * (0.8 + 0.005 * k));
  r->set_interface_force(5.4e1);
  r->set_kinetic_energy(1.1e-9);
  r->set_elastic_energy(2.3e-6);
  r->set_energy_ratio(4.8e-4);
  r->set_inertial_number(2.1e-4);
  r->set_contacts(712);
  r->set_wall_contacts(64);
  r->set_max_overlap(1.1e-3);
  r->set_mean_overlap(2.1e-4);
  r->set_contact_failures(0);
  r->set_contact_evaluations(14'700'000);
  r->set_drag_guard_hits(0);
  auto* t = r->mutable_timings();
  t->set_neighbour(0.021);
  t->set_contact(4.9);
  t->set_liquid(0.43);
  t->set_integrate(0.036);
  t->set_total(5.46);
  r->set_solid_fraction(0.8);
  stamp(e, v1::ROLE_DEM);
  return e;
}

}  // namespace

const Exchange& exchange(const std::string& name) {
  static const std::map<std::string, Exchange> all = [] {
    std::map<std::string, Exchange> m;
    m["dem"] = {"dem", dem_advance_request(), dem_report_reply(), v1::Envelope::kDemReport,
                v1::ROLE_DEM};
    m["fem"] = {"fem", fem_advance_request(), interface_state_reply(),
                v1::Envelope::kInterfaceState, v1::ROLE_FEM};
    return m;
  }();
  const auto it = all.find(name);
  if (it == all.end())
    throw std::invalid_argument("unknown exchange '" + name + "'; allowed: dem, fem");
  return it->second;
}

}  // namespace mushy::bench
