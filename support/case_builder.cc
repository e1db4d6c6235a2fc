#include "support/case_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "support/case_text.h"
#include "support/magnet_size.h"
#include "support/units.h"

namespace mushy {
namespace {

using case_text::join;
using case_text::toml_float;
using case_text::toml_quote;
using case_text::trim;

// A TOML example ("\"65 MN/mm\"") as it reads in a message ('65 MN/mm').
std::string example_for_message(const std::string& toml_text) {
  if (toml_text.size() >= 2 && toml_text.front() == '"' && toml_text.back() == '"') {
    return "'" + toml_text.substr(1, toml_text.size() - 2) + "'";
  }
  return toml_text;
}

std::string show(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "'" + n.as_string()->get() + "'";
    case toml::node_type::integer:
      return std::to_string(n.as_integer()->get());
    case toml::node_type::floating_point:
      return format_short(n.as_floating_point()->get());
    case toml::node_type::boolean:
      return n.as_boolean()->get() ? "true" : "false";
    case toml::node_type::array: {
      std::vector<std::string> parts;
      for (const auto& e : *n.as_array()) parts.push_back(show(e));
      return "[" + join(parts, ", ") + "]";
    }
    case toml::node_type::table:
      return "{...}";
    default:
      return "<date/time>";
  }
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "a list";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

bool looks_numeric(std::string_view s) {
  s = trim(s);
  if (s.empty()) return false;
  char* end = nullptr;
  const std::string copy(s);
  std::strtod(copy.c_str(), &end);
  return end == copy.c_str() + copy.size();
}

std::string section_keys(std::string_view section) {
  std::vector<std::string> names;
  for (const auto& k : case_schema()) {
    if (k.section == section) names.push_back(k.name);
  }
  return join(names, ", ");
}

std::vector<std::string> all_full_names() {
  std::vector<std::string> names;
  for (const auto& k : case_schema()) names.push_back(k.full_name());
  return names;
}

// "unknown key 'grains.cout'; did you mean 'grains.count'?" -- with a look across sections, since
// a key put in the wrong section is a common slip.
std::string unknown_key_message(std::string_view section, std::string_view key) {
  const std::string full = std::string(section) + "." + std::string(key);
  std::string msg = "unknown key '" + full + "'";
  std::vector<std::string> same_section;
  for (const auto& k : case_schema()) {
    if (k.section == section) same_section.push_back(k.name);
  }
  if (const std::string near = closest_name(key, same_section); !near.empty()) {
    return msg + "; did you mean '" + std::string(section) + "." + near + "'?";
  }
  for (const auto& k : case_schema()) {
    if (k.name == key) return msg + "; did you mean '" + k.full_name() + "'?";
  }
  if (const std::string near = closest_name(full, all_full_names()); !near.empty()) {
    return msg + "; did you mean '" + near + "'?";
  }
  return msg + "; keys of [" + std::string(section) + "]: " + section_keys(section);
}

std::string unknown_section_message(std::string_view section) {
  std::string msg = "unknown section [" + std::string(section) + "]";
  if (const std::string near = closest_name(section, schema_sections()); !near.empty()) {
    return msg + "; did you mean [" + near + "]?";
  }
  return msg + "; sections: " + join(schema_sections(), ", ");
}

}  // namespace

void CaseBuilder::error(const Located& at, const std::string& what) {
  located_errors.emplace_back(at.order, at.where + ": " + what);
}

CaseBuilder::Located CaseBuilder::where_of(const toml::node& n) const {
  const auto line = n.source().begin.line;
  if (!line) return whole_file();
  return {source + ":" + std::to_string(line), line};
}

std::vector<std::string> CaseBuilder::sorted_errors() {
  std::stable_sort(located_errors.begin(), located_errors.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& [order, text] : located_errors) out.push_back(std::move(text));
  return out;
}

void CaseBuilder::collect_file(const toml::table& root) {
  for (const auto& [k, node] : root) {
    const std::string section(k.str());
    const bool declared = std::find(schema_sections().begin(), schema_sections().end(), section) !=
                          schema_sections().end();
    if (!node.is_table()) {
      if (declared) {
        error(where_of(node),
              "'" + section + "' is a section: write it as [" + section + "] followed by its keys");
        continue;
      }
      std::string msg = "key '" + section + "' is outside any section";
      for (const auto& spec : case_schema()) {
        if (spec.name == section) {
          msg += "; did you mean '" + spec.full_name() + "' (under [" + spec.section + "])?";
          break;
        }
      }
      if (msg.back() != '?')
        msg += "; every key belongs to a section: " + join(schema_sections(), ", ");
      error(where_of(node), msg);
      continue;
    }
    if (!declared) {
      error(where_of(node), unknown_section_message(section));
      continue;
    }
    for (const auto& [key, value] : *node.as_table()) {
      const std::string full = section + "." + std::string(key.str());
      if (!find_key_spec(full)) {
        error(where_of(value), unknown_key_message(section, key.str()));
        continue;
      }
      raw[full] = Raw{&value, where_of(value), Case::Origin::kFile};
    }
  }
}

const toml::node* CaseBuilder::override_node(const KeySpec& spec, std::string_view text) {
  auto holder = std::make_unique<toml::table>();
  const auto unquote = [](std::string_view s) {
    s = trim(s);
    if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front()) {
      s = s.substr(1, s.size() - 2);
    }
    return std::string(s);
  };
  switch (spec.kind) {
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
    case KeyKind::kEnum:
    case KeyKind::kString:
      holder->insert_or_assign("v", unquote(text));
      break;
    case KeyKind::kPercentList: {
      const std::string_view t = trim(text);
      if (t.size() >= 2 && t.front() == '[' && t.back() == ']') {
        toml::array arr;
        std::string_view body = t.substr(1, t.size() - 2);
        while (!trim(body).empty()) {
          const auto comma = body.find(',');
          arr.push_back(unquote(body.substr(0, comma)));
          if (comma == std::string_view::npos) break;
          body.remove_prefix(comma + 1);
        }
        holder->insert_or_assign("v", std::move(arr));
      } else {
        holder->insert_or_assign("v", std::string(t));
      }
      break;
    }
    case KeyKind::kNumber:
    case KeyKind::kInteger:
    case KeyKind::kBool:
    case KeyKind::kIntegerList:
      try {
        toml::table parsed = toml::parse("v = " + std::string(trim(text)));
        if (parsed.contains("v") && parsed.size() == 1) {
          *holder = std::move(parsed);
          break;
        }
      } catch (const toml::parse_error&) {
        // Not a TOML value of any type: validation reports it as the wrong type.
      }
      holder->insert_or_assign("v", std::string(trim(text)));
      break;
  }
  const toml::node* n = holder->get("v");
  holders.push_back(std::move(holder));
  return n;
}

void CaseBuilder::collect_overrides(const std::vector<std::string>& overrides) {
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const std::string& o = overrides[i];
    const Located where{"override '" + o + "'", kOverrides + i};
    const auto eq = o.find('=');
    if (eq == std::string::npos) {
      error(where, "expected section.key=value, e.g. grains.solid_fraction=85%");
      continue;
    }
    const std::string key(trim(std::string_view(o).substr(0, eq)));
    const std::string_view value = std::string_view(o).substr(eq + 1);
    const KeySpec* spec = find_key_spec(key);
    if (!spec) {
      const auto dot = key.find('.');
      if (dot == std::string::npos) {
        std::string msg = "'" + key + "' is not section.key";
        if (const auto near = closest_name(key, all_full_names()); !near.empty()) {
          msg += "; did you mean '" + near + "'?";
        }
        error(where, msg);
      } else {
        const std::string section = key.substr(0, dot);
        if (std::find(schema_sections().begin(), schema_sections().end(), section) ==
            schema_sections().end()) {
          error(where, unknown_section_message(section));
        } else {
          error(where, unknown_key_message(section, key.substr(dot + 1)));
        }
      }
      continue;
    }
    raw[key] = Raw{override_node(*spec, value), where, Case::Origin::kOverride};
  }
}

std::optional<double> CaseBuilder::check_quantity(const KeySpec& spec, const toml::node& n,
                                                  const std::string& label,
                                                  const std::string& example,
                                                  std::vector<std::string>& problems) {
  const std::string noun = dimension_noun(spec.dim);
  if (!n.is_string()) {
    if (n.is_number()) {
      problems.push_back(label + " = " + show(n) + ": missing unit; write " + noun +
                         " as a string with its unit, such as " + example);
    } else {
      problems.push_back(label + " = " + show(n) + ": wrong type (" + type_name(n) +
                         "); expected " + noun + " as a string with its unit, such as " + example);
    }
    return std::nullopt;
  }
  const std::string& text = n.as_string()->get();
  Quantity q;
  try {
    q = parse_quantity(text);
  } catch (const UnitError& e) {
    problems.push_back(label + " = '" + text + "': " + e.what() + "; expected " + noun +
                       " such as " + example);
    return std::nullopt;
  }
  // Overflow in the unit's factor ("1e300 MN/mm") or a NaN must not reach a service as inf.
  if (!std::isfinite(q.si)) {
    problems.push_back(label + " = '" + text + "': is " + format_short(q.si) +
                       " in SI units, not a finite number; expected " + noun + " " +
                       spec.range.describe(spec.unit_factor, spec.unit));
    return std::nullopt;
  }
  if (q.dim != spec.dim) {
    if (q.dim.dimensionless()) {
      problems.push_back(label + " = '" + text + "': missing unit; expected " + noun + " such as " +
                         example);
    } else {
      problems.push_back(label + " = '" + text + "': unit has the dimension of " +
                         dimension_name(q.dim) + "; expected " + noun + " such as " + example);
    }
    return std::nullopt;
  }
  if (!spec.range.contains(q.si)) {
    problems.push_back(label + " = " + format_short(q.si / spec.unit_factor) + " " + spec.unit +
                       ": must be " + spec.range.describe(spec.unit_factor, spec.unit));
    return std::nullopt;
  }
  return q.si;
}

std::string CaseBuilder::wrong_type(const KeySpec& spec, const toml::node& n,
                                    const std::string& expected) {
  std::string msg = spec.full_name() + " = " + show(n) + ": wrong type (" + type_name(n) +
                    "); expected " + expected;
  if (n.is_string() && (spec.kind == KeyKind::kNumber || spec.kind == KeyKind::kInteger) &&
      looks_numeric(n.as_string()->get())) {
    msg += " (write it without quotes)";
  }
  if (n.is_string() && spec.kind == KeyKind::kBool) msg += " (without quotes)";
  return msg;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_quantity(
    const KeySpec& spec, const toml::node& n, std::vector<std::string>& problems) {
  const auto si =
      check_quantity(spec, n, spec.full_name(), example_for_message(spec.example), problems);
  if (!si) return std::nullopt;
  Entry e;
  e.value = *si;
  e.toml = toml_quote(n.as_string()->get());
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_number(const KeySpec& spec,
                                                               const toml::node& n,
                                                               std::vector<std::string>& problems) {
  const std::string key = spec.full_name();
  if (!n.is_number()) {
    problems.push_back(
        wrong_type(spec, n, "a number such as " + example_for_message(spec.example)));
    return std::nullopt;
  }
  const double v =
      n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
  if (!std::isfinite(v)) {
    problems.push_back(key + " = " + show(n) + ": must be a finite number " +
                       spec.range.describe(1.0, ""));
    return std::nullopt;
  }
  if (!spec.range.contains(v)) {
    problems.push_back(key + " = " + format_short(v) + ": must be " + spec.range.describe(1.0, ""));
    return std::nullopt;
  }
  Entry e;
  e.value = v;
  e.toml = toml_float(v);
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_integer(
    const KeySpec& spec, const toml::node& n, std::vector<std::string>& problems) {
  if (!n.is_integer()) {
    problems.push_back(
        wrong_type(spec, n, "an integer such as " + example_for_message(spec.example)));
    return std::nullopt;
  }
  const std::int64_t v = n.as_integer()->get();
  if (!spec.range.contains(static_cast<double>(v))) {
    problems.push_back(spec.full_name() + " = " + std::to_string(v) + ": must be " +
                       spec.range.describe(1.0, ""));
    return std::nullopt;
  }
  Entry e;
  e.value = v;
  e.toml = std::to_string(v);
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_enum(const KeySpec& spec,
                                                             const toml::node& n,
                                                             std::vector<std::string>& problems) {
  const std::string allowed = "one of " + join(spec.allowed, ", ");
  if (!n.is_string()) {
    problems.push_back(wrong_type(spec, n, allowed + " (a string)"));
    return std::nullopt;
  }
  const std::string& s = n.as_string()->get();
  if (std::find(spec.allowed.begin(), spec.allowed.end(), s) == spec.allowed.end()) {
    std::string msg = spec.full_name() + " = '" + s + "': must be " + allowed;
    if (const auto near = closest_name(s, spec.allowed); !near.empty()) {
      msg += "; did you mean '" + near + "'?";
    }
    problems.push_back(msg);
    return std::nullopt;
  }
  Entry e;
  e.value = s;
  e.toml = toml_quote(s);
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_bool(const KeySpec& spec,
                                                             const toml::node& n,
                                                             std::vector<std::string>& problems) {
  if (!n.is_boolean()) {
    problems.push_back(wrong_type(spec, n, "true or false"));
    return std::nullopt;
  }
  Entry e;
  e.value = n.as_boolean()->get();
  e.toml = n.as_boolean()->get() ? "true" : "false";
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_string(const KeySpec& spec,
                                                               const toml::node& n,
                                                               std::vector<std::string>& problems) {
  if (!n.is_string()) {
    problems.push_back(
        wrong_type(spec, n, "a string such as " + example_for_message(spec.example)));
    return std::nullopt;
  }
  const std::string& s = n.as_string()->get();
  if (spec.check) {
    if (const std::string why = spec.check(s); !why.empty()) {
      problems.push_back(spec.full_name() + " = '" + s + "': " + why);
      return std::nullopt;
    }
  }
  Entry e;
  e.value = s;
  e.toml = toml_quote(s);
  return e;
}

std::optional<std::int64_t> CaseBuilder::check_integer_element(const KeySpec& spec,
                                                               const toml::node& el,
                                                               const std::string& label,
                                                               std::vector<std::string>& problems) {
  if (!el.is_integer()) {
    problems.push_back(label + " = " + show(el) + ": wrong type (" + type_name(el) +
                       "); expected an integer");
    return std::nullopt;
  }
  const auto v = el.as_integer()->get();
  if (!spec.range.contains(static_cast<double>(v))) {
    problems.push_back(label + " = " + std::to_string(v) + ": must be " +
                       spec.range.describe(1.0, ""));
    return std::nullopt;
  }
  return v;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate_list(const KeySpec& spec,
                                                             const toml::node& n,
                                                             std::vector<std::string>& problems) {
  const std::string key = spec.full_name();
  const bool percents = spec.kind == KeyKind::kPercentList;
  const std::string what = percents ? "a list of percentages such as " + spec.example
                                    : "a list of integers such as " + spec.example;
  if (!n.is_array()) {
    problems.push_back(wrong_type(spec, n, what));
    return std::nullopt;
  }
  const toml::array& arr = *n.as_array();
  if (spec.list_length && arr.size() != spec.list_length) {
    problems.push_back(key + " = " + show(n) + ": must have " + std::to_string(spec.list_length) +
                       " elements, such as " + spec.example);
    return std::nullopt;
  }
  std::vector<double> doubles;
  std::vector<std::int64_t> ints;
  std::vector<std::string> texts;
  bool ok = true;
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const toml::node& el = *arr.get(i);
    const std::string label = key + "[" + std::to_string(i) + "]";
    if (percents) {
      const auto si = check_quantity(spec, el, label, "'25 %'", problems);
      if (!si) {
        ok = false;
        continue;
      }
      doubles.push_back(*si);
      texts.push_back(toml_quote(el.as_string()->get()));
    } else if (const auto v = check_integer_element(spec, el, label, problems); !v) {
      ok = false;
    } else {
      ints.push_back(*v);
      texts.push_back(std::to_string(*v));
    }
  }
  if (!ok) return std::nullopt;
  Entry e;
  if (percents) {
    e.value = std::move(doubles);
  } else {
    e.value = std::move(ints);
  }
  e.toml = "[" + join(texts, ", ") + "]";
  return e;
}

std::optional<CaseBuilder::Entry> CaseBuilder::validate(const KeySpec& spec, const toml::node& n,
                                                        std::vector<std::string>& problems) {
  switch (spec.kind) {
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
      return validate_quantity(spec, n, problems);
    case KeyKind::kNumber:
      return validate_number(spec, n, problems);
    case KeyKind::kInteger:
      return validate_integer(spec, n, problems);
    case KeyKind::kEnum:
      return validate_enum(spec, n, problems);
    case KeyKind::kBool:
      return validate_bool(spec, n, problems);
    case KeyKind::kString:
      return validate_string(spec, n, problems);
    case KeyKind::kPercentList:
    case KeyKind::kIntegerList:
      return validate_list(spec, n, problems);
  }
  return std::nullopt;
}

void CaseBuilder::resolve_all() {
  // run.fidelity first: its preset replaces the file's values (not the overrides') of its knobs.
  const std::vector<PresetValue>* preset = nullptr;
  if (const auto it = raw.find("run.fidelity"); it != raw.end())
    if (const auto* s = it->second.node->as_string()) preset = fidelity_preset(s->get());
  for (const auto& spec : case_schema()) {
    const std::string key = spec.full_name();
    const auto it = raw.find(key);
    const bool overridden = it != raw.end() && it->second.origin == Case::Origin::kOverride;
    const PresetValue* from_preset = nullptr;
    if (preset && !overridden)
      for (const auto& p : *preset)
        if (p.key == key) from_preset = &p;
    if (from_preset) {
      const toml::table t = toml::parse("v = " + from_preset->toml);
      std::vector<std::string> problems;
      auto e = validate(spec, *t.get("v"), problems);
      if (!e) throw std::logic_error("run.fidelity preset: bad value: " + join(problems, "; "));
      e->origin = Case::Origin::kPreset;
      entries[key] = std::move(*e);
      continue;
    }
    if (it != raw.end()) {
      std::vector<std::string> problems;
      if (auto e = validate(spec, *it->second.node, problems)) {
        e->origin = it->second.origin;
        entries[key] = std::move(*e);
      } else {
        failed.insert(key);
        for (const auto& p : problems) error(it->second.where, p);
      }
      continue;
    }
    switch (spec.default_kind) {
      case DefaultKind::kValue: {
        // Defaults go through the same validation as the file: a bad default is our bug.
        const toml::table t = toml::parse("v = " + spec.default_text);
        std::vector<std::string> problems;
        auto e = validate(spec, *t.get("v"), problems);
        if (!e) throw std::logic_error("case schema: bad default: " + join(problems, "; "));
        entries[key] = std::move(*e);
        break;
      }
      case DefaultKind::kUnset:
        entries[key] = Entry{};
        break;
      case DefaultKind::kRequired:
        failed.insert(key);
        error(whole_file(), "missing required key " + key + " (under [" + spec.section +
                                "]), e.g. " + spec.name + " = " + spec.example);
        break;
      case DefaultKind::kFileStem: {
        const std::string stem = std::filesystem::path(source).stem().string();
        if (spec.check) {
          if (const std::string why = spec.check(stem); !why.empty()) {
            failed.insert(key);
            error(whole_file(), key + " defaults to the file's stem '" + stem + "', which " + why +
                                    "; set " + key + " in [" + spec.section + "]");
            break;
          }
        }
        entries[key] = Entry{stem, toml_quote(stem), Case::Origin::kDefault, {}};
        break;
      }
    }
  }
}

bool CaseBuilder::ok(std::initializer_list<std::string_view> keys) const {
  for (const auto k : keys) {
    if (failed.count(k)) return false;
  }
  return true;
}

CaseBuilder::Located CaseBuilder::where_key(std::string_view key) const {
  const auto it = raw.find(key);
  return it == raw.end() ? whole_file() : it->second.where;
}

std::string CaseBuilder::shown(std::string_view key) const {
  const auto& e = entries.find(key)->second;
  return e.toml + (e.origin == Case::Origin::kDefault ? " (default)" : "");
}

void CaseBuilder::cross_checks() {
  if (ok({"grains.shape", "grains.aspect_ratio"}) &&
      std::get<std::string>(value("grains.shape")) == "disc" &&
      std::get<double>(value("grains.aspect_ratio")) != 1.0) {
    error(where_key("grains.shape"),
          "grains.shape = 'disc' requires grains.aspect_ratio = 1; "
          "got grains.aspect_ratio = " +
              shown("grains.aspect_ratio") + "; set grains.aspect_ratio = 1");
  }
  if (ok({"output.frames_at", "stroke.final_reduction"})) {
    const auto& frames = std::get<std::vector<double>>(value("output.frames_at"));
    const double final_reduction = std::get<double>(value("stroke.final_reduction"));
    // Reductions are compared as written in %, so "50 %" is not beyond "50 %" by rounding.
    const double tol = 1e-12;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (frames[i] > final_reduction + tol) {
        error(where_key("output.frames_at"),
              "output.frames_at[" + std::to_string(i) + "] = " + format_short(frames[i] * 100) +
                  " % is beyond stroke.final_reduction = " + shown("stroke.final_reduction") +
                  "; each frame must be in [0 %, " + format_short(final_reduction * 100) + " %]");
      }
      if (i > 0 && !(frames[i] > frames[i - 1])) {
        error(where_key("output.frames_at"),
              "output.frames_at = " + entries.find("output.frames_at")->second.toml +
                  ": must be ascending without repeats");
        break;
      }
    }
  }
  if (ok({"transport.heartbeat", "transport.liveness"})) {
    const double hb = std::get<double>(value("transport.heartbeat"));
    const double live = std::get<double>(value("transport.liveness"));
    if (!(hb < live / 4)) {
      error(where_key("transport.heartbeat"),
            "transport.heartbeat = " + shown("transport.heartbeat") +
                " must be below transport.liveness / 4 = " + format_short(live / 4) +
                " s, so that a few lost heartbeats are not taken for a dead service; "
                "lower transport.heartbeat or raise transport.liveness");
    }
  }
  for (const std::string service : {"fem", "dem"}) {
    const std::string exe = service + ".executable";
    const std::string ep = service + ".endpoint";
    if (ok({exe, ep}) && !std::holds_alternative<std::monostate>(value(exe)) &&
        !std::holds_alternative<std::monostate>(value(ep))) {
      error(where_key(ep), ep + " = " + shown(ep) + " and " + exe + " = " + shown(exe) +
                               " are both set; set one: an endpoint to connect to a running "
                               "service, or an executable to start");
    }
  }
}

void CaseBuilder::derive_magnet_size() {
  constexpr const char* kKey = "geometry.magnet_aspect_ratio";
  if (!ok({kKey, "geometry.magnet_width", "geometry.magnet_height", "geometry.dimension"}) ||
      std::holds_alternative<std::monostate>(value(kKey)))
    return;
  const MagnetSize m = magnet_at_aspect_ratio(
      std::get<double>(value("geometry.magnet_width")),
      std::get<double>(value("geometry.magnet_height")), std::get<double>(value(kKey)),
      std::get<std::string>(value("geometry.dimension")) == "axisymmetric");
  for (const auto& [key, v] : {std::pair{"geometry.magnet_width", m.width},
                               std::pair{"geometry.magnet_height", m.height}}) {
    Entry& e = entries.find(key)->second;
    e.value = v;
    e.changed_by = kKey;
  }
}

}  // namespace mushy
