#pragma once
// The quasi-static watch (time.max_inertial_number, time.on_inertial_excess): follows the
// inertial number and the kinetic/elastic energy ratio the DEM reports per increment, keeps
// their last and largest values, and acts the first time I exceeds the case's limit: a warning
// (once per run) or, with "error", an InertialExcess the run stops on like on a numerical
// failure (every finished increment kept in results.h5, the status saying why).
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "support/case.h"

namespace mushy::orchestrator {

struct InertialLimit {
  double max = 0.0;    // time.max_inertial_number
  bool error = false;  // time.on_inertial_excess = error
};

// time.max_inertial_number unset: no limit.
std::optional<InertialLimit> inertial_limit(const Case& c);

class InertialExcess : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

class QuasiStaticWatch {
 public:
  explicit QuasiStaticWatch(std::optional<InertialLimit> limit) : limit_(limit) {}
  // Increment k's values (NaN: not reported, never an excess). Returns the warning to print
  // the first time I exceeds the limit; throws InertialExcess with "error".
  std::optional<std::string> observe(std::uint32_t k, double inertial_number, double energy_ratio);
  // "quasi-static watch: I at the end ..., largest ... at increment ...; <verdict>"; empty when
  // nothing was observed.
  std::string summary() const;

  double last_inertial_number() const { return last_i_; }
  double largest_inertial_number() const { return max_i_; }
  double last_energy_ratio() const { return last_e_; }
  double largest_energy_ratio() const { return max_e_; }

 private:
  std::string excess(std::uint32_t k, double inertial_number) const;

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::optional<InertialLimit> limit_;
  bool warned_ = false;
  std::uint32_t observed_ = 0;
  double last_i_ = kNaN, max_i_ = kNaN, last_e_ = kNaN, max_e_ = kNaN;
  std::uint32_t max_i_at_ = 0, max_e_at_ = 0;
};

}  // namespace mushy::orchestrator
