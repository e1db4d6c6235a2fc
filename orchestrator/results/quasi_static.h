#pragma once
// The quasi-static bound on the inertial number I = γ̇ d √(ρ/P) the DEM reports per increment,
// shared by the run's watch (time.max_inertial_number) and the summary.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

namespace mushy::results {

// Below I ≈ 1e-3 a dense granular flow is quasi-static: the grains' inertia is negligible and
// the stresses do not depend on the rate (GDR MiDi, "On dense granular flows", Eur. Phys. J. E
// 14 (2004) 341-365: the quasi-static regime I < 1e-3, the dense inertial one up to ~0.1-1).
inline constexpr double kQuasiStaticInertialNumber = 1e-3;

// One sentence: did the run stay quasi-static? `largest` the largest inertial number over the
// run (NaN when the DEM reported none) at `increment`.
inline std::string quasi_static_verdict(double largest, std::uint32_t increment) {
  char b[320];
  if (!std::isfinite(largest)) {
    std::snprintf(b, sizeof b, "no inertial number was reported: quasi-static unknown");
  } else if (largest <= kQuasiStaticInertialNumber) {
    std::snprintf(b, sizeof b, "the run stayed quasi-static (I <= %g throughout)",
                  kQuasiStaticInertialNumber);
  } else {
    std::snprintf(b, sizeof b,
                  "the run did NOT stay quasi-static: I = %.3g at increment %u is above %g "
                  "(lower time.mass_scaling or the die speed)",
                  largest, increment, kQuasiStaticInertialNumber);
  }
  return b;
}

}  // namespace mushy::results
