#include "orchestrator/scheme/implicit_scheme.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mushy::orchestrator {
namespace {

double largest_move(const v1::InterfaceState& a, const v1::InterfaceState& b) {
  double d = 0.0;
  for (int i = 0; i + 1 < a.coords_size() && i + 1 < b.coords_size(); i += 2)
    d = std::max(d, std::hypot(a.coords(i) - b.coords(i), a.coords(i + 1) - b.coords(i + 1)));
  return d;
}

// Per iterate: |p_dem − p_fem| in MPa (and relative to p_fem) / the displacement change.
std::string history_text(const results::CouplingRecord& r) {
  std::string s;
  char b[128];
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%zu: %.3g MPa (%.3g) / %.3g", i ? ", " : "", i + 1,
                  1e-6 * r.history[i].pressure_difference, r.history[i].pressure_residual,
                  r.history[i].displacement_change);
    s += b;
  }
  return s;
}

}  // namespace

ImplicitScheme::ImplicitScheme(const Case& c, const RunSettings& settings)
    : TwoWayScheme(c, settings), update_(make_pressure_update(settings.coupling)) {}

ImplicitScheme::Start ImplicitScheme::start_increment(StrokeServices& s, std::uint32_t k,
                                                      double& fem_time) {
  const auto& cs = settings_.coupling;
  Start st{pressure_};
  if (cs.volume_held_predictor) {
    // The FEM's own volume-holding pressure: what a stiff liquid converges to.
    s.stage("fem_advance (predictor: the volume held)");
    const auto t = Clock::now();
    const v1::InterfaceState held = s.fem_advance(k);
    fem_time += seconds_since(t);
    if (held.has_magnet_pressure()) st.x.assign(st.x.size(), held.magnet_pressure());
    s.restore_fem("start");
  }
  // The FEM's compliance dV/dp by one probe below the first pressure (toward closing the cavity:
  // a rigid-plastic capsule runs away above its holding pressure, never below).
  if (cs.compliance_first_step) {
    s.stage("fem_advance (probing the capsule's compliance)");
    st.probe_dp = -1e-3 * std::max(std::abs(st.x[0]), cs.pressure_scale);
    std::vector<double> probe = st.x;
    for (double& v : probe) v += st.probe_dp;
    const auto t = Clock::now();
    st.probe_volume = s.fem_advance(k, &probe).magnet_volume();
    fem_time += seconds_since(t);
    s.restore_fem("start");
  }
  return st;
}

void ImplicitScheme::first_step(const Start& st, const v1::InterfaceState& iface,
                                const v1::DemReport& report) {
  // y = p_c + K (1 − V_ℓ/V_ℓ0): dy/dV = −K/V_ℓ, so H' = −s with s = K/V_ℓ × dV/dp.
  const double dvdp = (iface.magnet_volume() - st.probe_volume) / -st.probe_dp;
  const double s = settings_.coupling.liquid_bulk_modulus / report.liquid_volume() * dvdp;
  if (std::isfinite(s) && s > 0.0) update_->set_first_step(1.0 / (1.0 + s));
}

Increment ImplicitScheme::advance(StrokeServices& s, std::uint32_t k) {
  const auto& cs = settings_.coupling;
  Increment inc;
  s.stage("save_state (start of the increment)");
  s.save("start");
  update_->begin_increment();
  results::CouplingRecord& r = inc.coupling.emplace();
  const Start st = start_increment(s, k, inc.fem_time);
  std::vector<double> x = st.x, y;
  std::optional<v1::InterfaceState> previous;
  for (std::uint32_t i = 1;; ++i) {
    if (i > 1) {
      s.stage("restore_state (iterate " + std::to_string(i) + ")");
      s.restore("start");
    }
    s.stage("fem_advance (iterate " + std::to_string(i) + ")");
    const auto t = Clock::now();
    inc.interface = s.fem_advance(k, &x);
    inc.fem_time += seconds_since(t);
    inc.report = s.dem_advance(k, inc.interface);
    y = returned_pressure(inc.report);
    const PressureResidual res = pressure_residual(x, y);
    const double move =
        previous ? largest_move(*previous, inc.interface) / magnet_height_ : std::nan("");
    r.history.push_back({res.relative(), move, res.difference});
    r.iterations = i;
    r.pressure_residual = res.relative();
    r.displacement_change = move;
    // Both measured: the first iterate has no earlier interface to compare with.
    r.converged = res.within(cs.pressure_abs_tolerance, cs.pressure_tolerance) && previous &&
                  move <= cs.displacement_tolerance;
    r.pressure = x;
    if (r.converged || i >= cs.max_iterations) break;
    if (i == 1 && cs.compliance_first_step && inc.report.has_liquid_volume())
      first_step(st, inc.interface, inc.report);
    previous = inc.interface;
    x = update_->next(x, y);
    for (double v : x)
      if (!std::isfinite(v))
        throw std::runtime_error("increment " + std::to_string(k) + ": the " + update_->name() +
                                 " update gave a pressure that is not finite after iterate " +
                                 std::to_string(i) + " (residuals " + history_text(r) + ")");
  }
  iterations_ += r.iterations;
  pressure_ = r.pressure;
  returned_ = y;
  inc.returned = returned_;
  if (!r.converged) not_converged(s, k, r);
  return inc;
}

void ImplicitScheme::not_converged(StrokeServices& s, std::uint32_t k,
                                   const results::CouplingRecord& r) {
  const auto& cs = settings_.coupling;
  ++unconverged_;
  char b[400];
  std::snprintf(b, sizeof b,
                "increment %u: the implicit coupling did not converge in %u iterates "
                "(tolerances: |p_dem - p_fem| <= %.3g MPa + %.3g x |p_fem|, displacement %.3g "
                "of the magnet height); pressure |p_dem - p_fem| (relative to p_fem) / "
                "displacement residual per iterate: ",
                k, r.iterations, 1e-6 * cs.pressure_abs_tolerance, cs.pressure_tolerance,
                cs.displacement_tolerance);
  const std::string what = b + history_text(r);
  if (cs.fail_on_no_convergence)
    throw std::runtime_error(what +
                             ". Raise coupling.max_iterations, lower coupling.relaxation, use "
                             "coupling.acceleration = aitken or iqn-ils, or set "
                             "coupling.on_no_convergence = continue");
  s.note("  note: " + what + " (accepted: coupling.on_no_convergence = continue)");
}

std::string ImplicitScheme::summary(std::uint32_t increments) const {
  char b[200];
  std::snprintf(b, sizeof b, "  coupling (%s): %u iterates over %u increments, %u not converged",
                update_->name().c_str(), iterations_, increments, unconverged_);
  return b;
}

}  // namespace mushy::orchestrator
