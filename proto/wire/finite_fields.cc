#include "proto/wire/finite_fields.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <cmath>
#include <sstream>

namespace mushy::wire {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

std::string refusal(const std::string& path, double v) {
  std::ostringstream s;
  s << path << " = " << v << ": must be a finite number";
  return s.str();
}

std::string element(const std::string& path, int i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string check_message(const Message& m, const std::string& prefix) {
  const auto* r = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  r->ListFields(m, &fields);  // the fields set (repeated: non-empty)
  for (const FieldDescriptor* f : fields) {
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    const int n = f->is_repeated() ? r->FieldSize(m, f) : 1;
    for (int i = 0; i < n; ++i) {
      const std::string at = f->is_repeated() ? element(path, i) : path;
      double v = 0.0;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_DOUBLE:
          v = f->is_repeated() ? r->GetRepeatedDouble(m, f, i) : r->GetDouble(m, f);
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          v = f->is_repeated() ? r->GetRepeatedFloat(m, f, i) : r->GetFloat(m, f);
          break;
        case FieldDescriptor::CPPTYPE_MESSAGE: {
          const Message& sub =
              f->is_repeated() ? r->GetRepeatedMessage(m, f, i) : r->GetMessage(m, f);
          if (std::string bad = check_message(sub, at); !bad.empty()) return bad;
          continue;
        }
        default:
          continue;
      }
      if (!std::isfinite(v)) return refusal(at, v);
    }
  }
  return "";
}

}  // namespace

std::string first_non_finite(const Message& m, std::string_view prefix) {
  return check_message(m, std::string(prefix));
}

}  // namespace mushy::wire
