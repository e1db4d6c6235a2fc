#pragma once
// Valid values other than a key's default, for the tests that a key reaches where it is used:
// the setup field it declares (keys_reach_wire_test) and the service that takes it
// (tests/e2e/keys_echo_test).
#include <optional>
#include <string>
#include <vector>

#include "support/case.h"
#include "support/case_schema.h"

namespace mushy::orchestrator {

inline std::string unquoted(std::string s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// A quantity or number in the key's display unit, as an override writes it.
inline std::string shown(const KeySpec& k, double si) {
  if (k.kind == KeyKind::kNumber || k.kind == KeyKind::kInteger) return format_double(si);
  return format_double(si / k.unit_factor) + " " + k.unit;
}

// Values to try for `k` other than its default, most likely valid first.
inline std::vector<std::string> candidates(const KeySpec& k, const Case& base) {
  const std::string key = k.full_name();
  std::vector<std::string> out;
  switch (k.kind) {
    case KeyKind::kEnum:
      for (const auto& v : k.allowed)
        if (v != base.string(key)) out.push_back(v);
      break;
    case KeyKind::kBool:
      out.push_back(base.boolean(key) ? "false" : "true");
      break;
    case KeyKind::kString:
      if (!base.has(key) || unquoted(k.example) != base.string(key))
        out.push_back(unquoted(k.example));
      out.push_back("other-value");
      out.push_back("tcp://127.0.0.1:7777");
      break;
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
    case KeyKind::kNumber:
    case KeyKind::kInteger: {
      if (!base.has(key)) {
        out.push_back(unquoted(k.example));
        break;
      }
      const double d = k.kind == KeyKind::kInteger  ? static_cast<double>(base.integer(key))
                       : k.kind == KeyKind::kNumber ? base.number(key)
                                                    : base.quantity(key);
      std::vector<double> v = k.kind == KeyKind::kInteger
                                  ? std::vector<double>{d + 1, d - 1}
                                  : std::vector<double>{d * 1.5, d * 0.75, d * 1.01};
      if (k.range.lo && k.range.hi) v.push_back(0.5 * (*k.range.lo + *k.range.hi));
      for (double x : {1.0, 0.5, 2.0, -1.0}) v.push_back(x * k.unit_factor);
      for (double x : v)
        if (x != d && k.range.contains(x) && (k.kind != KeyKind::kInteger || x >= 0))
          out.push_back(shown(k, x));
      break;
    }
    case KeyKind::kIntegerList: {
      // Each element one up, then one down (metrics.grid is bounded by the grain count too).
      for (const int step : {1, -1}) {
        std::string s = "[";
        for (auto e : base.integer_list(key))
          s += (s.size() > 1 ? ", " : "") + std::to_string(e + step);
        out.push_back(s + "]");
      }
      break;
    }
    case KeyKind::kPercentList:
      out.push_back("[\"0 %\", \"10 %\"]");
      break;
  }
  return out;
}

// The case of `base` (overrides "key=value") with `k` = `value`; nullopt when it does not
// validate.
inline std::optional<Case> case_with(const KeySpec& k, const std::string& value,
                                     std::vector<std::string> base = {}) {
  base.push_back(k.full_name() + "=" + value);
  try {
    return Case::from_string("", "t.toml", base);
  } catch (const CaseError&) {
    return std::nullopt;
  }
}

}  // namespace mushy::orchestrator
