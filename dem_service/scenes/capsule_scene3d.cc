#include "dem_service/scenes/capsule_scene3d.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/metrics/metrics3d.h"
#include "dem_service/scenes/contract_fields.h"
#include "dem_service/scenes/params3d.h"
#include "dem_service/scenes/report3d.h"
#include "dem_service/scenes/scene_parameters.h"
#include "proto/wire/interface_kind.h"

namespace mushy::dem {
namespace {

double nan() {
  return std::numeric_limits<double>::quiet_NaN();
}

double grains_volume(const dem3d::Particles3D& p) {
  double v = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) v += dem3d::spheroid_volume(p.a[i], p.b[i]);
  return v;
}

// The interface's meridian profile as the wall's nodes (wire::check_interface_kind: refused
// unless InterfaceState.meridian, from the axis at the bottom to the axis at the top).
std::vector<Vec2> meridian_profile(const v1::InterfaceState& s, const std::string& where) {
  wire::check_interface_kind(s, true, where);
  std::vector<Vec2> profile(static_cast<std::size_t>(s.coords_size() / 2));
  for (std::size_t k = 0; k < profile.size(); ++k)
    profile[k] = {s.coords(static_cast<int>(2 * k)), s.coords(static_cast<int>(2 * k + 1))};
  return profile;
}

// The revolved surface's area: Σ π (r_a + r_b) L over the frustums (m²).
double revolved_area(const std::vector<Vec2>& profile) {
  double area = 0.0;
  for (std::size_t k = 0; k + 1 < profile.size(); ++k) {
    const Vec2 a = profile[k], b = profile[k + 1];
    area += std::numbers::pi * (a.x + b.x) * std::hypot(b.x - a.x, b.y - a.y);
  }
  return area;
}

}  // namespace

template <class Kernel>
CapsuleScene3D<Kernel>::CapsuleScene3D(const v1::DemSetup& setup)
    : engine_(engine3d_params_from(setup)), liquid_(setup) {
  if (setup.metrics().grid_nx() > 0) grid_nr_ = setup.metrics().grid_nx();
  if (setup.metrics().grid_ny() > 0) grid_nz_ = setup.metrics().grid_ny();
  time_scaling_ = time_scaling_from(setup.time());
}

template <class Kernel>
double CapsuleScene3D<Kernel>::liquid_volume() const {
  return engine_.profile().volume() - grains_volume(engine_.particles());
}

template <class Kernel>
v1::SetupReply CapsuleScene3D<Kernel>::pack(const v1::DemSetup& setup, const ProgressFn& progress) {
  const std::vector<Vec2> profile =
      meridian_profile(setup.initial_interface(), "dem_setup.initial_interface");
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const Vec2 p : profile)
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)},
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  const double radius = hi.x, height = hi.y - lo.y;
  // The packing fills a cylinder: the FEM's cavity must be one at 0 %.
  const double cylinder = std::numbers::pi * radius * radius * height;
  const double revolved = dem3d::RevolvedProfile(profile).volume();
  if (!(radius > 0.0 && height > 0.0) || std::abs(revolved - cylinder) > 1e-6 * cylinder)
    throw std::invalid_argument(
        "the 3D packing fills a cylinder: the initial axisymmetric interface must be one "
        "(revolved volume " +
        std::to_string(revolved) + " m^3 against " + std::to_string(cylinder) +
        " m^3 of its bounding cylinder)");
  const dem3d::PackingResult3D r = engine_.pack_cylinder(radius, height, progress);
  // The packing's cylinder starts at z = 0; the cavity at lo.y. Then the wall is the FEM's.
  dem3d::Particles3D grains = engine_.particles();
  for (double& z : grains.z) z += lo.y;
  engine_.clear_walls();
  engine_.set_profile(profile);
  engine_.place(grains);
  if (liquid_.active()) liquid_.set_reference_volume(liquid_volume());

  v1::SetupReply reply;
  auto* k = reply.mutable_packing();
  fill_packing(r, k);
  *reply.mutable_frame() = frame();
  return reply;
}

template <class Kernel>
v1::DemReport CapsuleScene3D<Kernel>::advance(const v1::InterfaceState& to, double duration,
                                              const ProgressFn& progress) {
  const std::vector<Vec2> target = meridian_profile(to, "dem_advance.target");
  if (target.size() != engine_.profile().nodes())
    throw std::invalid_argument(
        "the meridian profile has " + std::to_string(target.size()) + " nodes, the wall has " +
        std::to_string(engine_.profile().nodes()) + ": the FEM must keep its interface nodes");
  if (progress) progress("advancing", 0.0);
  const dem3d::IncrementStats3D s = engine_.advance_profile(target, duration / time_scaling_);
  if (progress) progress("advancing", 1.0);
  return report(s, to);
}

template <class Kernel>
v1::DemReport CapsuleScene3D<Kernel>::report(const dem3d::IncrementStats3D& s,
                                             const v1::InterfaceState& at) const {
  const dem3d::Measures3D m = engine_.measure();
  const dem3d::Particles3D& p = engine_.particles();
  const auto& prm = engine_.params();
  Vec2 lo, hi;
  engine_.profile().bounds(lo, hi);
  const dem3d::GridRZ g = dem3d::alignment_grid_rz(p, grid_nr_, grid_nz_, hi.x, lo.y, hi.y);
  v1::DemReport r = grains_report_3d(s, m, g, at, engine_.time());

  // The grains' mean normal force on the wall per unit of its revolved area.
  const double area = revolved_area(engine_.profile().node_list());
  const double pressure = s.mean_wall_force / area;
  r.set_mean_interface_pressure(pressure);
  const double p_liquid = liquid_.active() ? liquid_.add_to(r, pressure, liquid_volume()) : 0.0;
  // Per segment of the meridian profile: its frustum of the wall.
  const std::vector<double> wall = engine_.segment_pressure(s);
  for (int k = 0; k + 1 < at.segments_size(); k += 2)
    r.add_segment_pressure((wall.empty() ? pressure : wall[static_cast<std::size_t>(k / 2)]) +
                           p_liquid);
  r.set_interface_force(s.mean_wall_force);
  // Inertial number I = γ̇ d √(ρ/P), as in 2D, d the volume-equivalent diameter.
  const double rate = time_scaling_ * (at.time() > 0.0 ? at.reduction() / at.time() : 0.0) /
                      std::max(1e-12, 1.0 - at.reduction());
  const double b = p.size() ? p.b[0] : 0.0;
  const double diameter = 2.0 * b * std::cbrt(prm.aspect_ratio);
  r.set_inertial_number(pressure > 0.0
                            ? rate * diameter * std::sqrt(prm.density * prm.mass_scaling / pressure)
                            : nan());
  return r;
}

template <class Kernel>
v1::Frame CapsuleScene3D<Kernel>::frame() const {
  return frame_of_3d(engine_.particles());
}

template <class Kernel>
ParamList CapsuleScene3D<Kernel>::parameters() const {
  return capsule3d_parameters(engine_.params(), Kernel::name, grid_nr_, grid_nz_, time_scaling_,
                              liquid_.modulus());
}

template <class Kernel>
void CapsuleScene3D<Kernel>::save(const std::string& tag) {
  saved_.save(tag, engine_.save(), 0);
}

template <class Kernel>
void CapsuleScene3D<Kernel>::restore(const std::string& tag) {
  engine_.restore(saved_.find(tag));
}

template <class Kernel>
void CapsuleScene3D<Kernel>::write_state(dem::StateWriter& w) const {
  engine_.write_state(w);
  liquid_.write(w);
}

template <class Kernel>
void CapsuleScene3D<Kernel>::read_state(const dem::StateFile& file) {
  if (file.has("billet3d"))
    throw std::invalid_argument("state file '" + file.path() +
                                "' is a 3D billet's (with liquid cells), not a capsule's");
  CavityLiquid liquid = liquid_;
  liquid.read(file);
  engine_.read_state(file);  // leaves the engine as it was when it throws
  liquid_ = liquid;
}

template class CapsuleScene3D<dem3d::SphereKernel>;
template class CapsuleScene3D<dem3d::SpheroidKernel>;

}  // namespace mushy::dem
