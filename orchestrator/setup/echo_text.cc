#include "orchestrator/setup/echo_text.h"

#include <stdexcept>
#include <vector>

#include "orchestrator/setup/wire_fields.h"
#include "proto/enum_names.h"

namespace mushy::orchestrator {
namespace {

namespace pb = google::protobuf;

// One field's value as canonical text.
std::string canonical(const pb::Message& root, const std::string& path) {
  const auto [m, f] = field_at(root, path);
  if (!m || (f->has_presence() && !m->GetReflection()->HasField(*m, f))) return "unset";
  const pb::Reflection& r = *m->GetReflection();
  switch (f->cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
      return param_text(r.GetDouble(*m, f));
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return param_text(static_cast<double>(r.GetFloat(*m, f)));
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return param_text(r.GetInt32(*m, f));
    case pb::FieldDescriptor::CPPTYPE_INT64:
      return param_text(r.GetInt64(*m, f));
    case pb::FieldDescriptor::CPPTYPE_UINT32:
      return param_text(r.GetUInt32(*m, f));
    case pb::FieldDescriptor::CPPTYPE_UINT64:
      return param_text(r.GetUInt64(*m, f));
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      return param_text(r.GetBool(*m, f));
    case pb::FieldDescriptor::CPPTYPE_STRING:
      return r.GetString(*m, f);
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const int n = r.GetEnumValue(*m, f);
      return contract::key_value(*f->enum_type(), n).value_or("unset");
    }
    default:
      throw std::logic_error("expected_echo: " + path + " is not a scalar field");
  }
}

}  // namespace

std::optional<std::string> expected_echo(const KeySpec& k, WireSetup which,
                                         const pb::Message& setup) {
  std::vector<std::string> elements;
  std::optional<std::string> scalar;
  for (const WireTarget& t : k.wire) {
    if (t.setup != which) continue;
    if (t.element >= 0) {
      if (elements.size() <= static_cast<std::size_t>(t.element))
        elements.resize(static_cast<std::size_t>(t.element) + 1);
      elements[static_cast<std::size_t>(t.element)] = canonical(setup, t.field);
    } else {
      scalar = canonical(setup, t.field);
    }
  }
  if (!elements.empty()) return param_list_text(elements);
  return scalar;
}

std::optional<std::string> echoed(const ParamList& echo, const std::string& key) {
  for (const auto& [k, v] : echo)
    if (k == key) return v;
  return std::nullopt;
}

}  // namespace mushy::orchestrator
