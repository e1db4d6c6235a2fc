#include "orchestrator/progress_line.h"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace mushy::orchestrator {

ProgressLine::ProgressLine(bool enabled)
    : enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()) {}

void ProgressLine::status(const std::string& text) {
  if (!enabled_ || !tty_) return;
  std::fprintf(stderr, "\r\033[K%s", text.c_str());
  std::fflush(stderr);
  dirty_ = true;
}

void ProgressLine::message(const std::string& text) {
  if (!enabled_) return;
  if (dirty_) std::fprintf(stderr, "\r\033[K");
  dirty_ = false;
  std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::warning(const std::string& text) {
  if (dirty_) std::fprintf(stderr, "\r\033[K");
  dirty_ = false;
  std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::increment(std::uint32_t k, std::uint32_t n, double reduction, double alignment,
                             std::uint64_t steps, double dem_seconds, double inertial_number,
                             double energy_ratio) {
  if (!enabled_) return;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = k > 0 ? elapsed / k * (n - k) : 0.0;
  auto measure = [](double v) {
    if (!std::isfinite(v)) return std::string("-");
    char b[32];
    std::snprintf(b, sizeof b, "%.2g", v);
    return std::string(b);
  };
  char line[320];
  std::snprintf(line, sizeof line,
                "increment %u/%u  reduction %5.1f %%  A %.4f  I %s  Ek/Ee %s  %llu DEM steps in "
                "%.1f s  elapsed %.0f s  eta %.0f s",
                k, n, 100.0 * reduction, alignment, measure(inertial_number).c_str(),
                measure(energy_ratio).c_str(), static_cast<unsigned long long>(steps), dem_seconds,
                elapsed, eta);
  if (tty_) {
    status(line);
  } else if (k == n || k % std::max<std::uint32_t>(1, n / 10) == 0) {
    message(line);
  }
}

void ProgressLine::finish() {
  if (enabled_ && dirty_) std::fprintf(stderr, "\n");
  dirty_ = false;
}

}  // namespace mushy::orchestrator
