#include "orchestrator/scheme/coupling_scheme.h"

#include <stdexcept>

#include "orchestrator/scheme/explicit_scheme.h"
#include "orchestrator/scheme/fem_only_scheme.h"
#include "orchestrator/scheme/implicit_scheme.h"
#include "orchestrator/scheme/one_way_scheme.h"
#include "orchestrator/scheme/replay_scheme.h"
#include "orchestrator/scheme/rigid_dies_scheme.h"

namespace mushy::orchestrator {

std::unique_ptr<CouplingScheme> make_coupling_scheme(const Case& c, const RunSettings& settings) {
  switch (settings.mode) {
    case CouplingMode::kOneWay:
      return std::make_unique<OneWayScheme>(c, settings);
    case CouplingMode::kTwoWayExplicit:
      return std::make_unique<ExplicitScheme>(c, settings);
    case CouplingMode::kTwoWayImplicit:
      return std::make_unique<ImplicitScheme>(c, settings);
    case CouplingMode::kNone:
      return std::make_unique<RigidDiesScheme>(c, settings);
    case CouplingMode::kFemOnly:
      return std::make_unique<FemOnlyScheme>(c, settings);
    case CouplingMode::kReplay:
      return std::make_unique<ReplayScheme>(settings);
  }
  throw std::logic_error("run.mode: a mode without its coupling scheme");
}

}  // namespace mushy::orchestrator
