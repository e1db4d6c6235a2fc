#include "orchestrator/setup/wire_fields.h"

#include <google/protobuf/text_format.h>

#include <stdexcept>

namespace mushy::orchestrator {
namespace pb = google::protobuf;
namespace {

const pb::FieldDescriptor* field_named(const pb::Descriptor& d, const std::string& name,
                                       const std::string& path, bool last) {
  const pb::FieldDescriptor* f = d.FindFieldByName(name);
  if (!f)
    throw std::logic_error("setup field '" + path + "': " + d.name() + " has no field '" + name +
                           "'");
  if (!last && (f->type() != pb::FieldDescriptor::TYPE_MESSAGE || f->is_repeated()))
    throw std::logic_error("setup field '" + path + "': " + name + " is not a message");
  if (last && (f->type() == pb::FieldDescriptor::TYPE_MESSAGE || f->is_repeated()))
    throw std::logic_error("setup field '" + path + "': " + name + " is not a single value");
  return f;
}

}  // namespace

std::pair<pb::Message*, const pb::FieldDescriptor*> mutable_field_at(pb::Message& root,
                                                                     const std::string& path) {
  pb::Message* m = &root;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    const bool last = dot == std::string::npos;
    const auto* f = field_named(*m->GetDescriptor(), path.substr(start, dot - start), path, last);
    if (last) return {m, f};
    m = m->GetReflection()->MutableMessage(m, f);
    start = dot + 1;
  }
}

std::pair<const pb::Message*, const pb::FieldDescriptor*> field_at(const pb::Message& root,
                                                                   const std::string& path) {
  const pb::Message* m = &root;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    const bool last = dot == std::string::npos;
    const auto* f = field_named(*m->GetDescriptor(), path.substr(start, dot - start), path, last);
    if (last) return {m, f};
    if (!m->GetReflection()->HasField(*m, f)) return {nullptr, f};
    m = &m->GetReflection()->GetMessage(*m, f);
    start = dot + 1;
  }
}

std::string field_text(const pb::Message& root, const std::string& path) {
  const auto [m, f] = field_at(root, path);
  if (!m || (f->has_presence() && !m->GetReflection()->HasField(*m, f))) return "unset";
  std::string out;
  pb::TextFormat::PrintFieldValueToString(*m, f, -1, &out);
  return out;
}

}  // namespace mushy::orchestrator
