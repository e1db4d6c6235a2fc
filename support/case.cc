#include "support/case.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include "support/case_builder.h"
#include "support/case_schema.h"
#include "support/case_text.h"
#include "support/units.h"

namespace mushy {

using case_text::join;
using case_text::one_line;

CaseError::CaseError(std::string source, std::vector<std::string> errors)
    : std::runtime_error([&] {
        std::string head = "case '" + source + "': " + std::to_string(errors.size()) +
                           (errors.size() == 1 ? " error" : " errors");
        for (const auto& e : errors) head += "\n  " + e;
        return head;
      }()),
      source_(std::move(source)),
      errors_(std::move(errors)) {}

Case Case::from_string(std::string_view text, std::string_view source_name,
                       const std::vector<std::string>& overrides) {
  CaseBuilder b;
  b.source = std::string(source_name);
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source();
    throw CaseError(b.source, {b.source + ":" + std::to_string(s.begin.line) + ":" +
                               std::to_string(s.begin.column) +
                               ": not valid TOML: " + std::string(e.description())});
  }
  b.collect_file(root);
  b.collect_overrides(overrides);
  b.resolve_all();
  b.cross_checks();
  b.derive_magnet_size();
  if (!b.located_errors.empty()) throw CaseError(b.source, b.sorted_errors());
  Case c;
  c.source_ = b.source;
  c.text_ = std::string(text);
  c.overrides_ = overrides;
  c.entries_ = std::move(b.entries);
  return c;
}

Case Case::load(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw CaseError(path.string(),
                    {"cannot open case file '" + path.string() + "': check the path (relative to " +
                     std::filesystem::current_path().string() + ")"});
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  return from_string(buf.str(), path.string(), overrides);
}

const Case::Entry& Case::entry(std::string_view key, const char* accessor) const {
  const KeySpec* spec = find_key_spec(key);
  if (!spec) {
    throw std::logic_error(std::string("Case::") + accessor + "('" + std::string(key) +
                           "'): not a declared key (see case_schema.cc)");
  }
  const std::string_view a = accessor;
  bool fits = false;
  switch (spec->kind) {
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
      fits = a == "quantity";
      break;
    case KeyKind::kNumber:
      fits = a == "number";
      break;
    case KeyKind::kInteger:
      fits = a == "integer";
      break;
    case KeyKind::kEnum:
    case KeyKind::kString:
      fits = a == "string";
      break;
    case KeyKind::kBool:
      fits = a == "boolean";
      break;
    case KeyKind::kPercentList:
      fits = a == "quantity_list";
      break;
    case KeyKind::kIntegerList:
      fits = a == "integer_list";
      break;
  }
  if (!fits && a != "has" && a != "origin") {
    throw std::logic_error(std::string("Case::") + accessor + "('" + std::string(key) +
                           "'): the key is " + spec->kind_name());
  }
  const Entry& e = entries_.find(key)->second;
  if (std::holds_alternative<std::monostate>(e.value) && a != "has" && a != "origin") {
    throw std::logic_error(std::string("Case::") + accessor + "('" + std::string(key) +
                           "'): the key is unset; check has() first");
  }
  return e;
}

double Case::quantity(std::string_view key) const {
  return std::get<double>(entry(key, "quantity").value);
}
double Case::number(std::string_view key) const {
  return std::get<double>(entry(key, "number").value);
}
std::int64_t Case::integer(std::string_view key) const {
  return std::get<std::int64_t>(entry(key, "integer").value);
}
std::string Case::string(std::string_view key) const {
  return std::get<std::string>(entry(key, "string").value);
}
bool Case::boolean(std::string_view key) const {
  return std::get<bool>(entry(key, "boolean").value);
}
bool Case::has(std::string_view key) const {
  return !std::holds_alternative<std::monostate>(entry(key, "has").value);
}
std::vector<double> Case::quantity_list(std::string_view key) const {
  return std::get<std::vector<double>>(entry(key, "quantity_list").value);
}
std::vector<std::int64_t> Case::integer_list(std::string_view key) const {
  return std::get<std::vector<std::int64_t>>(entry(key, "integer_list").value);
}
Case::Origin Case::origin(std::string_view key) const {
  return entry(key, "origin").origin;
}

namespace {

const char* origin_tag(Case::Origin o) {
  switch (o) {
    case Case::Origin::kDefault:
      return "default";
    case Case::Origin::kFile:
      return "file";
    case Case::Origin::kOverride:
      return "override";
    case Case::Origin::kPreset:
      return "run.fidelity preset";
  }
  return "";
}

// "7860 kg/m^3" for a density, "0.8" for a percent; empty when SI adds nothing.
std::string si_note(const KeySpec& spec, double si) {
  if (spec.kind == KeyKind::kPercent) return format_short(si);
  const std::string u = si_unit(spec.dim);
  return format_short(si) + (u.empty() ? "" : " " + u);
}

}  // namespace

std::string Case::resolved_toml() const {
  std::ostringstream out;
  out << "# Resolved case: every key with the value the run used (SI in the comments).\n";
  out << "# source: " << one_line(source_) << "\n";
  for (const auto& o : overrides_) out << "# override: " << one_line(o) << "\n";
  std::string section;
  for (const auto& spec : case_schema()) {
    if (spec.section != section) {
      section = spec.section;
      out << "\n[" << section << "]\n";
    }
    const Entry& e = entries_.find(spec.full_name())->second;
    if (std::holds_alternative<std::monostate>(e.value)) {
      out << "# " << spec.name << ": unset (default)\n";
      continue;
    }
    out << spec.name << " = " << e.toml;
    std::vector<std::string> notes;
    if (spec.kind == KeyKind::kQuantity || spec.kind == KeyKind::kPercent) {
      notes.push_back(si_note(spec, std::get<double>(e.value)));
    }
    if (!spec.unit_note.empty()) notes.push_back(spec.unit_note);
    if (e.origin != Origin::kFile) notes.push_back(origin_tag(e.origin));
    if (!e.changed_by.empty()) notes.push_back("text as stated, value set by " + e.changed_by);
    if (!notes.empty()) out << "  # " << join(notes, "; ");
    out << "\n";
  }
  return out.str();
}

std::string Case::describe() const {
  std::ostringstream out;
  out << "case '" << std::get<std::string>(entries_.find("run.name")->second.value) << "' from "
      << source_;
  if (!overrides_.empty()) out << " with overrides: " << join(overrides_, ", ");
  out << "\n";
  std::size_t width = 0;
  for (const auto& spec : case_schema()) width = std::max(width, spec.name.size());
  std::string section;
  for (const auto& spec : case_schema()) {
    if (spec.section != section) {
      section = spec.section;
      out << "[" << section << "]\n";
    }
    const Entry& e = entries_.find(spec.full_name())->second;
    std::string line = "  " + spec.name + std::string(width - spec.name.size(), ' ') + " = ";
    if (std::holds_alternative<std::monostate>(e.value)) {
      line += "(unset)";
    } else {
      line += e.toml;
      if (spec.kind == KeyKind::kQuantity || spec.kind == KeyKind::kPercent) {
        line += "  = " + si_note(spec, std::get<double>(e.value));
      } else if (!spec.unit_note.empty()) {
        line += " " + spec.unit_note;
      }
    }
    if (e.origin == Origin::kDefault) line += "   [default]";
    if (e.origin == Origin::kOverride) line += "   [override]";
    if (e.origin == Origin::kPreset) line += "   [run.fidelity preset]";
    if (!e.changed_by.empty()) line += "   [text as stated, value set by " + e.changed_by + "]";
    out << line << "\n";
  }
  return out.str();
}

}  // namespace mushy
