#pragma once
// The declared keys of a case file: every key, its kind, default, allowed range or values and
// help text live in one table, declared section by section beside the other keys of the same
// module (support/schema/*_keys.cc). Loading (case.h), the CLI's --help-keys, the docs and the
// services' setup messages (each key names its wire field, WireTarget) all read this table, so a
// key cannot exist in one place and not in another.
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "support/units.h"

namespace mushy {

enum class KeyKind {
  kQuantity,     // a string "number unit" of a given dimension, stored in SI
  kPercent,      // a string "80 %", stored as a fraction
  kNumber,       // a TOML float or integer, dimensionless
  kInteger,      // a TOML integer
  kEnum,         // a string out of `allowed`
  kBool,         // true / false
  kString,       // free text, optionally checked
  kPercentList,  // an array of percent strings, each stored as a fraction
  kIntegerList,  // an array of integers
};

// How a key gets its value when the case does not set it.
enum class DefaultKind {
  kValue,     // `default_text` (TOML text of the value)
  kRequired,  // the case must set it
  kUnset,     // optional: left unset, has() is false
  kFileStem,  // run.name: the stem of the case file's name
};

// An allowed interval, in SI (for percentages: fractions). Unbounded ends are nullopt.
struct Range {
  std::optional<double> lo;
  std::optional<double> hi;
  bool lo_open = false;
  bool hi_open = false;

  bool contains(double v) const;
  // "in (0 %, 95 %]", "> 0 MN/mm", ">= 1": bounds shown in the key's unit (factor: SI per unit).
  std::string describe(double unit_factor, std::string_view unit) const;
  bool bounded() const { return lo || hi; }
};

// Whether a key is an approximation knob (a setting that trades accuracy for speed, which
// `mushy study` varies), and which way it is more accurate: the end of its levels a study takes
// as the reference. kListed: no natural order (an enumeration); the last level listed is.
enum class Knob { kNone, kSmallerIsAccurate, kLargerIsAccurate, kListed };

// Which setup message of the contract a key is sent in.
enum class WireSetup { kFem, kDem };

// Where a key's value goes on the wire: a field of FemSetup or DemSetup, by its path of field
// names ("liquid.density" of DemSetup). orchestrator/setup/case_setup.cc copies the value there
// by reflection (units SI, enumerations as the contract's enum by proto/enum_names.h);
// `hook`: a computed translation in case_setup.cc fills the field instead (e.g. run.mode ->
// scene), the target naming what it feeds; geometry.magnet_aspect_ratio's targets are filled by
// the case reader, which resizes geometry.magnet_width and magnet_height (support/magnet_size.h).
struct WireTarget {
  WireSetup setup = WireSetup::kDem;
  std::string field;
  int element = -1;  // list keys: the element sent (metrics.grid [nx, ny])
  bool hook = false;
};

struct KeySpec {
  std::string section;
  std::string name;
  KeyKind kind = KeyKind::kNumber;
  // kQuantity / kPercent / kPercentList: the expected dimension and the unit values are shown in.
  Dimension dim;
  std::string unit;
  double unit_factor = 1.0;  // SI per `unit`
  DefaultKind default_kind = DefaultKind::kValue;
  std::string default_text;          // TOML text, e.g. "\"65 MN/mm\"", "500", "[4, 4]"
  Range range;                       // numeric kinds and each element of a list
  std::vector<std::string> allowed;  // kEnum
  std::size_t list_length = 0;       // lists: required length, 0 = any
  std::string example;               // a valid value as TOML text, for messages
  std::string help;                  // what it is, in which unit it is written
  std::string unit_note;             // non-quantity units, e.g. "MiB" for an integer size
  // kString: returns an empty string when the value is fine, else what is wrong and allowed.
  std::function<std::string(const std::string&)> check;
  // Where the value is sent; empty for keys the orchestrator alone reads (`orchestrator_only`).
  std::vector<WireTarget> wire;
  bool orchestrator_only = false;
  Knob knob = Knob::kNone;

  // Declaration helpers: quantity(...).to_dem("liquid.density").to_fem("...").
  KeySpec to_dem(std::string field, int element = -1) &&;
  KeySpec to_fem(std::string field) &&;
  KeySpec to_dem_by_hook(std::string field) &&;
  KeySpec to_fem_by_hook(std::string field) &&;
  KeySpec for_orchestrator() &&;
  KeySpec approximation(Knob direction) &&;

  std::string full_name() const { return section + "." + name; }
  std::string kind_name() const;  // "density", "percent", "integer", "one of ...", ...
};

// The knob values of a run.fidelity preset ("fast", "default", "accurate") as TOML text by
// key, or nullptr for "case" (no preset) and unknown names.
struct PresetValue {
  std::string key;
  std::string toml;
};
const std::vector<PresetValue>* fidelity_preset(std::string_view name);

// "smaller is more accurate", ... ; "" for kNone.
std::string knob_text(Knob k);

// Every key, in declaration order (grouped by section).
const std::vector<KeySpec>& case_schema();
// nullptr when the key is not declared. `full` is "section.key".
const KeySpec* find_key_spec(std::string_view full);
// Section names in declaration order.
const std::vector<std::string>& schema_sections();
// Every key with its kind, default, allowed values and help, grouped by section
// (for the docs and the CLI's --help-keys).
std::string schema_help();

// The declared name closest to `name` (edit distance), or "" when nothing is close.
// `candidates` are compared as given.
std::string closest_name(std::string_view name, const std::vector<std::string>& candidates);

// Shortest text that reads back to the same double ("0.5", "1e-10", "65").
std::string format_double(double v);
// %.12g: for messages, where float noise would distract (120 % not 119.99999999999999 %).
std::string format_short(double v);

}  // namespace mushy
