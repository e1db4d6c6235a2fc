#pragma once
// Every floating-point field of a contract message finite, checked where the message enters a
// service (issue 17): an inf or NaN sent by a client, or by an orchestrator whose checks missed
// it, must be refused naming its field, not turn into a run that reports 0 steps or 0 pressure.
#include <string>
#include <string_view>

namespace google::protobuf {
class Message;
}

namespace mushy::wire {

// "" when every float and double field of `m` (nested messages and repeated elements
// included) is finite; else "<prefix>.<path> = <value>: must be a finite number", naming the
// first one by its field path (e.g. "dem_advance.target.coords[3] = inf"). A DemSetup's field
// paths are the case keys (contact.normal_stiffness), so the message names the key too.
std::string first_non_finite(const google::protobuf::Message& m, std::string_view prefix);

}  // namespace mushy::wire
