#pragma once
// The canonical text of a case key's value, as the services echo what they took
// (SetupReply.parameters) and the orchestrator compares it with what it sent
// (orchestrator/setup/echo_text.h): numbers as the shortest text that reads back to the same
// value (std::to_chars), booleans true / false, enumerations by their case-file names
// (proto/enum_names.h), lists as the case file writes them, "[4, 4]". Equal values, equal text.
#include <charconv>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

namespace mushy {

// Key -> canonical text, in the order a service lists them.
using ParamList = std::vector<std::pair<std::string, std::string>>;

inline std::string param_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string param_text(bool v) {
  return v ? "true" : "false";
}

template <std::integral T>
requires(!std::same_as<T, bool>) std::string param_text(T v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// "[a, b]" from the elements' texts.
inline std::string param_list_text(const std::vector<std::string>& elements) {
  std::string s = "[";
  for (std::size_t i = 0; i < elements.size(); ++i) s += (i ? ", " : "") + elements[i];
  return s + "]";
}

}  // namespace mushy
