#include "proto/enum_names.h"

#include <cctype>
#include <stdexcept>

namespace mushy::contract {

std::string enum_prefix(const google::protobuf::EnumDescriptor& e) {
  std::string p;
  for (const char c : e.name()) {
    if (std::isupper(static_cast<unsigned char>(c)) && !p.empty()) p += '_';
    p += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return p + '_';
}

std::optional<std::string> key_value(const google::protobuf::EnumDescriptor& e, int number) {
  const auto* v = e.FindValueByNumber(number);
  if (!v || number == 0) return std::nullopt;
  const std::string prefix = enum_prefix(e);
  const std::string& name = v->name();
  if (name.compare(0, prefix.size(), prefix) != 0)
    throw std::logic_error("contract enum " + e.full_name() + ": value " + name +
                           " does not start with " + prefix);
  std::string k;
  for (std::size_t i = prefix.size(); i < name.size(); ++i) {
    const char c = name[i];
    k += c == '_' ? '-' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return k;
}

std::vector<std::string> key_values(const google::protobuf::EnumDescriptor& e) {
  std::vector<std::string> out;
  for (int i = 0; i < e.value_count(); ++i) {
    if (auto k = key_value(e, e.value(i)->number())) out.push_back(std::move(*k));
  }
  return out;
}

const google::protobuf::EnumValueDescriptor* value_of(const google::protobuf::EnumDescriptor& e,
                                                      std::string_view key_name) {
  std::string name = enum_prefix(e);
  for (const char c : key_name)
    name += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  const auto* v = e.FindValueByName(name);
  return v && v->number() != 0 ? v : nullptr;
}

std::string join_values(const std::vector<std::string>& allowed) {
  std::string s;
  for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", " : "") + allowed[i];
  return s;
}

std::string require_key_value(const google::protobuf::EnumDescriptor& e, int number,
                              std::string_view key) {
  if (auto k = key_value(e, number)) return *k;
  throw std::invalid_argument(std::string(key) + " = " + std::to_string(number) +
                              " (unset or unknown to this service): allowed are " +
                              join_values(key_values(e)));
}

}  // namespace mushy::contract
