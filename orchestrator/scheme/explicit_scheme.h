#pragma once
// run.mode = two-way-explicit: the FEM advances under the pressure the DEM last returned, then
// the DEM follows its interface; once per increment, not iterated.
#include "orchestrator/scheme/two_way_scheme.h"

namespace mushy::orchestrator {

class ExplicitScheme : public TwoWayScheme {
 public:
  using TwoWayScheme::TwoWayScheme;
  // The next increment starts from the DEM's last answer.
  std::string resume(StrokeServices& s, const ResumeFrom& from,
                     const std::vector<v1::InterfaceState>& recorded) override;
  Increment advance(StrokeServices& s, std::uint32_t k) override;
};

}  // namespace mushy::orchestrator
