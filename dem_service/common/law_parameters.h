#pragma once
// The contact laws' parameters by their case-file keys, as both engines list them in their
// checkpoints (a restored engine with other values would not continue the run that wrote it).
// Params: EngineParams or Engine3DParams, which name these members alike.
#include "dem_service/common/param_text.h"
#include "dem_service/state/state_file.h"

namespace mushy::dem {

template <class Params>
void add_law_parameters(const Params& p, StateParameters& out) {
  out.insert(out.end(),
             {
                 {"contact.normal_law", p.normal_law},
                 {"contact.tangential_law", p.tangential_law},
                 {"contact.normal_stiffness", param_text(p.laws.normal_stiffness)},
                 {"contact.tangential_stiffness", param_text(p.laws.tangential_stiffness)},
                 {"contact.normal_damping_ratio", param_text(p.laws.normal_damping_ratio)},
                 {"contact.tangential_damping_ratio", param_text(p.laws.tangential_damping_ratio)},
                 {"contact.friction", param_text(p.friction)},
                 {"contact.wall_friction", param_text(p.wall_friction)},
             });
}

}  // namespace mushy::dem
