#pragma once
// CaseBuilder: how Case::from_string (case.h) turns TOML text and overrides into a validated
// Case. Internal to the case reader.
#include <toml++/toml.h>

#include <cstdint>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "support/case.h"
#include "support/case_schema.h"

namespace mushy {

// Builds a Case: collects raw values from the file and the overrides, validates each against
// its KeySpec, fills defaults, then runs the cross-checks. Problems accumulate in
// `located_errors`.
struct CaseBuilder {
  using Entry = Case::Entry;

  // Errors are listed in file order (by line), then those of the file as a whole, then the
  // overrides' in the order given.
  struct Located {
    std::string where;
    std::uint64_t order = 0;
  };
  struct Raw {
    const toml::node* node = nullptr;
    Located where;  // "file.toml:12" or "override 'k=v'"
    Case::Origin origin = Case::Origin::kFile;
  };

  std::string source;
  std::map<std::string, Raw, std::less<>> raw;
  std::map<std::string, Entry, std::less<>> entries;
  std::set<std::string, std::less<>> failed;          // keys whose value did not validate
  std::vector<std::unique_ptr<toml::table>> holders;  // keep parsed values alive

  static constexpr std::uint64_t kWholeFile = std::uint64_t{1} << 40;
  static constexpr std::uint64_t kOverrides = std::uint64_t{1} << 41;
  std::vector<std::pair<std::uint64_t, std::string>> located_errors;

  void error(const Located& at, const std::string& what);

  Located where_of(const toml::node& n) const;
  Located whole_file() const { return {source, kWholeFile}; }

  std::vector<std::string> sorted_errors();

  // ------------------------------------------------------------------ collecting
  void collect_file(const toml::table& root);

  // Turns the text of an override into the TOML value the file would hold, by the key's kind.
  const toml::node* override_node(const KeySpec& spec, std::string_view text);

  void collect_overrides(const std::vector<std::string>& overrides);

  // ------------------------------------------------------------------ validating one value
  // Each check returns nullopt after adding its problem (without location) to `problems`.
  std::optional<double> check_quantity(const KeySpec& spec, const toml::node& n,
                                       const std::string& label, const std::string& example,
                                       std::vector<std::string>& problems);

  std::string wrong_type(const KeySpec& spec, const toml::node& n, const std::string& expected);

  // Each validate_* checks a value of one kind; nullopt after adding its problems.
  std::optional<Entry> validate_quantity(const KeySpec& spec, const toml::node& n,
                                         std::vector<std::string>& problems);

  std::optional<Entry> validate_number(const KeySpec& spec, const toml::node& n,
                                       std::vector<std::string>& problems);

  std::optional<Entry> validate_integer(const KeySpec& spec, const toml::node& n,
                                        std::vector<std::string>& problems);

  std::optional<Entry> validate_enum(const KeySpec& spec, const toml::node& n,
                                     std::vector<std::string>& problems);

  std::optional<Entry> validate_bool(const KeySpec& spec, const toml::node& n,
                                     std::vector<std::string>& problems);

  std::optional<Entry> validate_string(const KeySpec& spec, const toml::node& n,
                                       std::vector<std::string>& problems);

  // One element of an integer list, `label` = "key[i]".
  std::optional<std::int64_t> check_integer_element(const KeySpec& spec, const toml::node& el,
                                                    const std::string& label,
                                                    std::vector<std::string>& problems);

  // Percent and integer lists: the length, then every element (all of their problems).
  std::optional<Entry> validate_list(const KeySpec& spec, const toml::node& n,
                                     std::vector<std::string>& problems);

  // A value against its KeySpec: the Entry, or nullopt after adding its problems (without
  // location) to `problems`.
  std::optional<Entry> validate(const KeySpec& spec, const toml::node& n,
                                std::vector<std::string>& problems);

  // ------------------------------------------------------------------ all keys
  void resolve_all();

  // ------------------------------------------------------------------ cross-checks
  bool ok(std::initializer_list<std::string_view> keys) const;
  Located where_key(std::string_view key) const;
  const Case::Value& value(std::string_view key) const { return entries.find(key)->second.value; }
  std::string shown(std::string_view key) const;

  void cross_checks();

  // ------------------------------------------------------------------ derived values
  // geometry.magnet_aspect_ratio: the magnet resized (support/magnet_size.h), after the checks.
  void derive_magnet_size();
};

}  // namespace mushy
