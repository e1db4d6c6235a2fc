#pragma once
// The run's progress on the terminal: one line rewritten in place on a terminal, one line per
// increment otherwise (logs, CI).
#include <chrono>
#include <cstdio>
#include <string>

namespace mushy::orchestrator {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  void status(const std::string& text);   // transient (overwritten by the next)
  void message(const std::string& text);  // permanent line
  // A permanent line shown even with output.progress = false: what puts the results in doubt.
  void warning(const std::string& text);
  // inertial_number, energy_ratio: the DEM's quasi-static measures (NaN: not reported, "-").
  void increment(std::uint32_t k, std::uint32_t n, double reduction, double alignment,
                 std::uint64_t steps, double dem_seconds, double inertial_number,
                 double energy_ratio);
  void finish();

 private:
  bool enabled_, tty_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mushy::orchestrator
