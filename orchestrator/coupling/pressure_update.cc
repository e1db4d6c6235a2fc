#include "orchestrator/coupling/pressure_update.h"

#include <stdexcept>

#include "orchestrator/coupling/aitken_relaxation.h"
#include "orchestrator/coupling/constant_relaxation.h"
#include "orchestrator/coupling/iqn_ils.h"
#include "orchestrator/setup/case_setup.h"

namespace mushy::orchestrator {

std::unique_ptr<PressureUpdate> make_pressure_update(const CouplingSettings& s) {
  if (s.acceleration == "constant") return std::make_unique<ConstantRelaxation>(s.relaxation);
  if (s.acceleration == "aitken") return std::make_unique<AitkenRelaxation>(s.relaxation);
  if (s.acceleration == "iqn-ils") return std::make_unique<IqnIls>(s.relaxation, s.iqn_reuse);
  throw std::invalid_argument("coupling.acceleration = '" + s.acceleration +
                              "': allowed are constant, aitken, iqn-ils");
}

}  // namespace mushy::orchestrator
