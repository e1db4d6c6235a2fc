#pragma once
// The update of the exchanged pressure between the iterates of an implicit two-way increment.
// The FEM takes a pressure x, the DEM answers with y = H(x) (its interface pressure after
// following the FEM's interface); the increment is converged at the fixed point x = H(x).
//
//   begin_increment()   at the start of each increment (a new fixed-point problem)
//   next(x, y)          after each iterate: the pressure for the next one
//
// x and y have one value (the mean pressure) or one per interface segment; their size is fixed
// for a run. Implementations: constant under-relaxation, Aitken, IQN-ILS.
#include <memory>
#include <string>
#include <vector>

namespace mushy::orchestrator {

struct CouplingSettings;

class PressureUpdate {
 public:
  virtual ~PressureUpdate() = default;
  virtual void begin_increment() = 0;
  // The relaxation of this increment's first update, when the caller knows the map's slope
  // (the FEM's compliance probed): 1/(1 + s) is the Newton step for a slope −s. Updates without
  // a first step of their own (constant relaxation) ignore it.
  virtual void set_first_step(double /*omega*/) {}
  virtual std::vector<double> next(const std::vector<double>& x, const std::vector<double>& y) = 0;
  virtual std::string name() const = 0;
};

// coupling.acceleration onto its implementation.
std::unique_ptr<PressureUpdate> make_pressure_update(const CouplingSettings& settings);

}  // namespace mushy::orchestrator
