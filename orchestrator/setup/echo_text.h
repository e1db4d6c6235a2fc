#pragma once
// What a service should echo for a case key (SetupReply.parameters): the canonical text
// (support/param_text.h) of the setup field(s) the key feeds, as the orchestrator sent them.
// The one place where what the case setup writes is compared with what a service took.
#include <google/protobuf/message.h>

#include <optional>
#include <string>

#include "support/case_schema.h"
#include "support/param_text.h"

namespace mushy::orchestrator {

// The text `k` should be echoed with by the service of `setup` (FemSetup for kFem, DemSetup
// for kDem); nullopt when `k` feeds no field of that setup. A list key (metrics.grid) is the
// list of its elements' fields; "unset" for an optional field without a value.
std::optional<std::string> expected_echo(const KeySpec& k, WireSetup which,
                                         const google::protobuf::Message& setup);

// The echoed value of `key` in `echo`; nullopt when the service did not list it.
std::optional<std::string> echoed(const ParamList& echo, const std::string& key);

}  // namespace mushy::orchestrator
