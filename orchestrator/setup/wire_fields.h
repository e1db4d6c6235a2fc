#pragma once
// A setup message's fields by path ("liquid.density" of DemSetup), the reflection under
// case_setup.cc's copying of declared keys onto the wire (support/case_schema.h WireTarget).
#include <google/protobuf/message.h>

#include <string>
#include <utility>

namespace mushy::orchestrator {

// The message holding the field `path` names and the field; the messages on the way are created.
// std::logic_error when a name on the path is not a field (a declaration naming a wrong target).
std::pair<google::protobuf::Message*, const google::protobuf::FieldDescriptor*> mutable_field_at(
    google::protobuf::Message& root, const std::string& path);
// As above, read-only: nullptr message when a message on the way is unset.
std::pair<const google::protobuf::Message*, const google::protobuf::FieldDescriptor*> field_at(
    const google::protobuf::Message& root, const std::string& path);
// The field's value as text ("unset" for an optional field without a value), for comparisons.
std::string field_text(const google::protobuf::Message& root, const std::string& path);

}  // namespace mushy::orchestrator
