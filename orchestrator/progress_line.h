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
  void increment(std::uint32_t k, std::uint32_t n, double reduction, double alignment,
                 std::uint64_t steps, double dem_seconds);
  void finish();

 private:
  bool enabled_, tty_;
  bool dirty_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mushy::orchestrator
