#pragma once
// run.mode = one-way (the thesis's method): each FEM increment's interface drives the DEM, and
// nothing goes back. Pipelined (run.pipeline): the FEM solves increment k+1 while the DEM follows
// k. The DEM sees the same interfaces in the same order, so its results are the sequential run's.
#include <future>

#include "orchestrator/scheme/fem_scheme.h"

namespace mushy::orchestrator {

class OneWayScheme : public FemScheme {
 public:
  using FemScheme::FemScheme;
  Increment advance(StrokeServices& s, std::uint32_t k) override;
  void stop() override;

 private:
  std::future<v1::InterfaceState> ahead_;  // pipelined: the next increment's FEM solve
};

}  // namespace mushy::orchestrator
