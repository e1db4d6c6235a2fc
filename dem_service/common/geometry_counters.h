#pragma once
// Counts of the contact geometry over a step or a run, both engines. Nothing that fails is
// dropped: the record of a failed iteration (or of its fallback) is still used, and counted here.
#include <cstdint>

namespace mushy::dem {

struct GeometryCounters {
  std::uint64_t evaluations = 0;        // grain-grain geometry calls (past the bounding test)
  std::uint64_t failures = 0;           // the chosen pair method did not converge
  std::uint64_t fallback_failures = 0;  // its fallback (the robust method) neither (3D)
  std::uint64_t wall_failures = 0;      // an iterative wall contact did not converge (3D)

  std::uint64_t all_failures() const { return failures + fallback_failures + wall_failures; }
  GeometryCounters& operator+=(const GeometryCounters& o) {
    evaluations += o.evaluations;
    failures += o.failures;
    fallback_failures += o.fallback_failures;
    wall_failures += o.wall_failures;
    return *this;
  }
};

}  // namespace mushy::dem
