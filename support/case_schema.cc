#include "support/case_schema.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>

#include "support/schema/section_keys.h"

namespace mushy {
namespace internal {
namespace {

// Every key, in the order of `mushy keys` and the docs; each section's keys are declared
// beside those of the other sections of its module (support/schema/).
std::vector<KeySpec> build_schema() {
  std::vector<KeySpec> k;
  schema::declare_run_keys(k);
  schema::declare_geometry_keys(k);
  schema::declare_stroke_keys(k);
  schema::declare_fem_keys(k);
  schema::declare_dem_keys(k);
  schema::declare_grains_keys(k);
  schema::declare_contact_keys(k);
  schema::declare_liquid_keys(k);
  schema::declare_time_keys(k);
  schema::declare_packing_keys(k);
  schema::declare_metrics_keys(k);
  schema::declare_output_keys(k);
  schema::declare_coupling_keys(k);
  schema::declare_transport_keys(k);
  schema::mark_approximation_knobs(k);
  return k;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace
}  // namespace internal

bool Range::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::describe(double unit_factor, std::string_view unit) const {
  const auto show = [&](double si) {
    std::string s = format_short(si / unit_factor);
    if (!unit.empty()) s += " " + std::string(unit);
    return s;
  };
  if (lo && hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + show(*lo) + ", " + show(*hi) +
           (hi_open ? ")" : "]");
  }
  if (lo) return (lo_open ? "> " : ">= ") + show(*lo);
  if (hi) return (hi_open ? "< " : "<= ") + show(*hi);
  return "any value";
}

std::string KeySpec::kind_name() const {
  switch (kind) {
    case KeyKind::kQuantity:
      return dimension_name(dim) + " (" + unit + ")";
    case KeyKind::kPercent:
      return "percent";
    case KeyKind::kNumber:
      return "number";
    case KeyKind::kInteger:
      return unit_note.empty() ? "integer" : "integer (" + unit_note + ")";
    case KeyKind::kEnum: {
      std::string s = "one of";
      for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", " : " ") + allowed[i];
      return s;
    }
    case KeyKind::kBool:
      return "true or false";
    case KeyKind::kString:
      return "string";
    case KeyKind::kPercentList:
      return "list of percents";
    case KeyKind::kIntegerList:
      return list_length ? "list of " + std::to_string(list_length) + " integers"
                         : "list of integers";
  }
  return "?";
}

KeySpec KeySpec::to_dem(std::string field, int element) && {
  wire.push_back({WireSetup::kDem, std::move(field), element, false});
  return std::move(*this);
}

KeySpec KeySpec::to_fem(std::string field) && {
  wire.push_back({WireSetup::kFem, std::move(field), -1, false});
  return std::move(*this);
}

KeySpec KeySpec::to_dem_by_hook(std::string field) && {
  wire.push_back({WireSetup::kDem, std::move(field), -1, true});
  return std::move(*this);
}

KeySpec KeySpec::to_fem_by_hook(std::string field) && {
  wire.push_back({WireSetup::kFem, std::move(field), -1, true});
  return std::move(*this);
}

KeySpec KeySpec::for_orchestrator() && {
  orchestrator_only = true;
  return std::move(*this);
}

KeySpec KeySpec::approximation(Knob direction) && {
  knob = direction;
  return std::move(*this);
}

std::string knob_text(Knob k) {
  switch (k) {
    case Knob::kNone:
      return "";
    case Knob::kSmallerIsAccurate:
      return "smaller is more accurate";
    case Knob::kLargerIsAccurate:
      return "larger is more accurate";
    case Knob::kListed:
      return "no natural order: a study takes the last level listed as its reference";
  }
  return "";
}

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = internal::build_schema();
  return schema;
}

const KeySpec* find_key_spec(std::string_view full) {
  for (const auto& k : case_schema()) {
    if (full.size() == k.section.size() + 1 + k.name.size() && full.starts_with(k.section) &&
        full[k.section.size()] == '.' && full.substr(k.section.size() + 1) == k.name) {
      return &k;
    }
  }
  return nullptr;
}

const std::vector<std::string>& schema_sections() {
  static const std::vector<std::string> sections = [] {
    std::vector<std::string> s;
    for (const auto& k : case_schema()) {
      if (std::find(s.begin(), s.end(), k.section) == s.end()) s.push_back(k.section);
    }
    return s;
  }();
  return sections;
}

std::string schema_help() {
  std::ostringstream out;
  out << "Case file keys (TOML). Quantities are strings with a unit, e.g. \"65 MN/mm\"; known "
         "units: "
      << known_units() << ".\n";
  std::string section;
  for (const auto& k : case_schema()) {
    if (k.section != section) {
      section = k.section;
      out << "\n[" << section << "]\n";
    }
    out << "  " << k.full_name() << "  (" << k.kind_name() << ")\n";
    out << "      default: ";
    switch (k.default_kind) {
      case DefaultKind::kValue:
        out << k.default_text;
        break;
      case DefaultKind::kRequired:
        out << "none, required";
        break;
      case DefaultKind::kUnset:
        out << "unset (e.g. " << k.example << ")";
        break;
      case DefaultKind::kFileStem:
        out << "the case file's stem";
        break;
    }
    if (k.range.bounded()) {
      out << "; allowed: " << k.range.describe(k.unit_factor, k.unit);
      if (k.kind == KeyKind::kPercentList || k.kind == KeyKind::kIntegerList) out << " each";
    }
    out << "\n      " << k.help << "\n";
    if (k.knob != Knob::kNone)
      out << "      approximation knob (mushy study --vary): " << knob_text(k.knob) << "\n";
  }
  return out.str();
}

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = internal::edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close means a typo, not a different word: at most a third of the letters changed.
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string format_double(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

std::string format_short(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

}  // namespace mushy
