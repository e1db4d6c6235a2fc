#pragma once
// A validated case: a TOML case file plus command-line overrides, checked against the declared
// schema (case_schema.h) and converted to SI. Every error of a file is collected and reported at
// once, each naming the key, the value and what is allowed.
//
//   Case c = Case::load("cases/upsetting.toml", {"grains.solid_fraction=85%"});
//   double k_n = c.quantity("contact.normal_stiffness");  // N/m
#include <cstdint>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace mushy {

// Bad input: a case file or override that does not validate. what() lists every error, one per
// line, under a first line naming the source.
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string source, std::vector<std::string> errors);
  const std::string& source() const { return source_; }
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::string source_;
  std::vector<std::string> errors_;
};

class Case {
 public:
  enum class Origin { kDefault, kFile, kOverride, kPreset };

  // Reads and validates `path`; `overrides` are "section.key=value" strings applied on top.
  // Throws CaseError with all problems found.
  static Case load(const std::filesystem::path& path,
                   const std::vector<std::string>& overrides = {});
  // As load(), from text; `source_name` stands for the file name in messages and gives the
  // default run.name (its stem).
  static Case from_string(std::string_view text, std::string_view source_name,
                          const std::vector<std::string>& overrides = {});

  // Typed accessors by "section.key". Asking for an undeclared key, with the wrong accessor, or
  // for an unset optional key is a programming error: std::logic_error.
  double quantity(std::string_view key) const;  // SI; percent: fraction
  double number(std::string_view key) const;
  std::int64_t integer(std::string_view key) const;
  std::string string(std::string_view key) const;  // string and enum keys
  bool boolean(std::string_view key) const;
  bool has(std::string_view key) const;  // false only for an unset optional key
  std::vector<double> quantity_list(std::string_view key) const;  // SI
  std::vector<std::int64_t> integer_list(std::string_view key) const;
  Origin origin(std::string_view key) const;

  const std::string& text() const { return text_; }  // the file as given
  const std::string& source() const { return source_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

  // Every key with its effective value and unit, as TOML that loads back to the same values
  // (what the run really used; stored with the results).
  std::string resolved_toml() const;
  // A human listing by section: key, value (and SI value), where it came from.
  std::string describe() const;

 private:
  using Value = std::variant<std::monostate, double, std::int64_t, bool, std::string,
                             std::vector<double>, std::vector<std::int64_t>>;
  struct Entry {
    Value value;
    std::string toml;  // the value as TOML text (quantities keep the text as written)
    Origin origin = Origin::kDefault;
    // The key whose value changed `value` after reading (`toml` keeps the text as stated, so
    // that resolved_toml() loads back to the same value); empty: as read.
    std::string changed_by;
  };
  friend struct CaseBuilder;

  const Entry& entry(std::string_view key, const char* accessor) const;

  std::string source_;
  std::string text_;
  std::vector<std::string> overrides_;
  std::map<std::string, Entry, std::less<>> entries_;
};

}  // namespace mushy
