// What identifies a run in its results file (root attributes and the case text).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mushy::results {

struct RunInfo {
  std::string run_name;
  std::string mode;  // "one-way", "two-way-explicit", "two-way-implicit", "none", "replay"
  std::string fem_backend;
  std::string dem_backend;
  std::string case_text;               // the case file as given
  std::string resolved_case;           // after defaults and overrides, as the run used it
  std::vector<std::string> overrides;  // "key=value" from the command line
  uint64_t seed = 0;
  std::string software_version;
};

// Wall seconds spent on one increment, by component.
struct IncrementTimes {
  double fem = 0;
  double dem = 0;
  double transport = 0;
  double total = 0;
};

}  // namespace mushy::results
