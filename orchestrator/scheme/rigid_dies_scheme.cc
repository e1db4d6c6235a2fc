#include "orchestrator/scheme/rigid_dies_scheme.h"

namespace mushy::orchestrator {

void RigidDiesScheme::start(StrokeServices& s) {
  s.note("  no FEM (run.mode = none): a billet between flat dies");
}

v1::InterfaceState RigidDiesScheme::dies(std::uint32_t k) const {
  const double w = case_.quantity("geometry.magnet_width");
  const double h0 = case_.quantity("geometry.magnet_height");
  const double r = settings_.final_reduction * k / settings_.increments;
  v1::InterfaceState s;
  s.set_increment(k);
  s.set_reduction(r);
  s.set_time(r * h0 / case_.quantity("stroke.die_speed"));
  s.set_lower_die(0.0);
  s.set_upper_die(h0 * (1.0 - r));
  s.set_dimension_nodes(2);
  s.set_mesh_quality(1.0);
  // The outline the grains are packed in: the whole section, or in axisymmetry its meridian
  // profile (InterfaceState.meridian).
  const bool axi = case_.string("geometry.dimension") == "axisymmetric";
  s.set_meridian(axi);
  if (k == 0 && axi)
    for (double v : {0.0, 0.0, w / 2, 0.0, w / 2, h0, 0.0, h0}) s.add_coords(v);
  else if (k == 0)
    for (double v : {-w / 2, 0.0, w / 2, 0.0, w / 2, h0, -w / 2, h0}) s.add_coords(v);
  return s;
}

// The dies' starting positions stand for the interface at 0 % (no outline: no capsule).
v1::SetupReply RigidDiesScheme::set_up(StrokeServices& /*s*/) {
  v1::SetupReply r;
  *r.mutable_interface() = dies(0);
  r.mutable_interface()->clear_coords();
  return r;
}

v1::InterfaceState RigidDiesScheme::packing_interface(const v1::InterfaceState& /*setup*/) const {
  return dies(0);
}

Increment RigidDiesScheme::advance(StrokeServices& s, std::uint32_t k) {
  const auto t0 = Clock::now();
  Increment inc;
  inc.interface = dies(k);
  inc.fem_time = seconds_since(t0);
  inc.report = s.dem_advance(k, inc.interface);
  return inc;
}

}  // namespace mushy::orchestrator
