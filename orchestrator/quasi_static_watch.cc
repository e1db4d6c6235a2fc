#include "orchestrator/quasi_static_watch.h"

#include <cmath>
#include <cstdio>

#include "orchestrator/results/quasi_static.h"

namespace mushy::orchestrator {
namespace {

// The largest finite value so far: NaN neither counts nor erases.
void track(double v, std::uint32_t k, double& max, std::uint32_t& at) {
  if (std::isfinite(v) && !(v <= max)) {
    max = v;
    at = k;
  }
}

std::string short_number(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

std::optional<InertialLimit> inertial_limit(const Case& c) {
  if (!c.has("time.max_inertial_number")) return std::nullopt;
  return InertialLimit{c.number("time.max_inertial_number"),
                       c.string("time.on_inertial_excess") == "error"};
}

std::string QuasiStaticWatch::excess(std::uint32_t k, double inertial_number) const {
  char b[512];
  std::snprintf(b, sizeof b,
                "the inertial number I = %.3g at increment %u exceeds time.max_inertial_number "
                "= %g: the grains' inertia, not the press, sets their flow (quasi-static is I <= "
                "%g); lower time.mass_scaling or the die speed (stroke.die_speed)",
                inertial_number, k, limit_->max, results::kQuasiStaticInertialNumber);
  return b;
}

std::optional<std::string> QuasiStaticWatch::observe(std::uint32_t k, double inertial_number,
                                                     double energy_ratio) {
  ++observed_;
  last_i_ = inertial_number;
  last_e_ = energy_ratio;
  track(inertial_number, k, max_i_, max_i_at_);
  track(energy_ratio, k, max_e_, max_e_at_);
  if (!limit_ || !(inertial_number > limit_->max)) return std::nullopt;
  if (limit_->error)
    throw InertialExcess(excess(k, inertial_number) +
                         " (time.on_inertial_excess = error stops the run; \"warn\" goes on)");
  if (warned_) return std::nullopt;
  warned_ = true;
  return "  warning: " + excess(k, inertial_number) +
         " (warned once; time.on_inertial_excess = error stops the run)";
}

std::string QuasiStaticWatch::summary() const {
  if (observed_ == 0) return "";
  return "  quasi-static watch: inertial number I " + short_number(last_i_) +
         " at the end, largest " + short_number(max_i_) +
         (std::isfinite(max_i_) ? " at increment " + std::to_string(max_i_at_) : "") +
         "; kinetic/elastic energy " + short_number(last_e_) + " at the end, largest " +
         short_number(max_e_) +
         (std::isfinite(max_e_) ? " at increment " + std::to_string(max_e_at_) : "") + "; " +
         results::quasi_static_verdict(max_i_, max_i_at_);
}

}  // namespace mushy::orchestrator
