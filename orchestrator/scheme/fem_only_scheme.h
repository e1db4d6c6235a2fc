#pragma once
// run.mode = fem-only: the capsule FEM alone (no grains, no DEM service). What stands for the
// DEM's report has every measured value NaN, so results.h5 reads "not computed", not 0.
#include "orchestrator/scheme/fem_scheme.h"

namespace mushy::orchestrator {

class FemOnlyScheme : public FemScheme {
 public:
  using FemScheme::FemScheme;
  bool uses_dem() const override { return false; }
  void start(StrokeServices& s) override;
  Increment advance(StrokeServices& s, std::uint32_t k) override;
};

}  // namespace mushy::orchestrator
