#include "support/units.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

namespace mushy {
namespace internal {
namespace {

struct BaseUnit {
  std::string_view symbol;
  double factor;
  Dimension dim;
  bool prefixable;
};

// The base symbols. "g" is 1e-3 kg so that "kg", "g", "mg" all follow from the prefixes.
constexpr std::array<BaseUnit, 11> kBaseUnits{{
    {"m", 1.0, dims::kLength, true},
    {"g", 1e-3, dims::kMass, true},
    {"s", 1.0, dims::kTime, true},
    {"N", 1.0, dims::kForce, true},
    {"Pa", 1.0, dims::kPressure, true},
    {"rad", 1.0, dims::kAngle, true},
    {"min", 60.0, dims::kTime, false},
    {"h", 3600.0, dims::kTime, false},
    {"deg", std::numbers::pi / 180.0, dims::kAngle, false},
    {"\u00b0", std::numbers::pi / 180.0, dims::kAngle, false},
    {"%", 0.01, dims::kPercent, false},
}};

struct Prefix {
  std::string_view symbol;
  double factor;
};

constexpr std::array<Prefix, 10> kPrefixes{{
    {"p", 1e-12},
    {"n", 1e-9},
    {"u", 1e-6},
    {"\u00b5", 1e-6},  // micro sign
    {"\u03bc", 1e-6},  // Greek mu, which keyboards often give instead
    {"m", 1e-3},
    {"c", 1e-2},
    {"k", 1e3},
    {"M", 1e6},
    {"G", 1e9},
}};

struct NamedDimension {
  Dimension dim;
  std::string_view name;
  std::string_view noun;
  std::string_view si;
};

constexpr std::array<NamedDimension, 17> kNamed{{
    {dims::kDimensionless, "dimensionless", "a plain number", ""},
    {dims::kMass, "mass", "a mass", "kg"},
    {dims::kLength, "length", "a length", "m"},
    {dims::kTime, "time", "a time", "s"},
    {dims::kArea, "area", "an area", "m^2"},
    {dims::kVolume, "volume", "a volume", "m^3"},
    {dims::kFrequency, "frequency", "a frequency", "1/s"},
    {dims::kSpeed, "speed", "a speed", "m/s"},
    {dims::kAcceleration, "acceleration", "an acceleration", "m/s^2"},
    {dims::kForce, "force", "a force", "N"},
    {dims::kStiffness, "force/length", "a stiffness (force/length)", "N/m"},
    {dims::kPressure, "pressure", "a pressure", "Pa"},
    {dims::kEnergy, "energy", "an energy", "J"},
    {dims::kDensity, "density", "a density", "kg/m^3"},
    {dims::kViscosity, "dynamic viscosity", "a dynamic viscosity", "Pa*s"},
    {dims::kAngle, "angle", "an angle", "rad"},
    {dims::kPercent, "percent", "a percentage", ""},
}};

const NamedDimension* find_named(const Dimension& dim) {
  for (const auto& n : kNamed) {
    if (n.dim == dim) return &n;
  }
  return nullptr;
}

std::string formula(const Dimension& d, bool si_symbols) {
  const std::array<std::pair<std::string_view, int>, 5> parts{{
      {si_symbols ? "kg" : "mass", d.mass},
      {si_symbols ? "m" : "length", d.length},
      {si_symbols ? "s" : "time", d.time},
      {si_symbols ? "rad" : "angle", d.angle},
      {si_symbols ? "%" : "percent", d.percent},
  }};
  std::string out;
  for (const auto& [name, e] : parts) {
    if (e == 0) continue;
    if (!out.empty()) out += si_symbols ? "*" : "\u00b7";
    out += name;
    if (e != 1) {
      out += '^';  // appended in two steps: GCC 12 warns falsely (-Wrestrict) on "^" + str
      out += std::to_string(e);
    }
  }
  return out;
}

// Recursive-descent parser over one unit expression. `whole` is the full text the user wrote,
// quoted in every message so the error can be found in the case file.
class UnitParser {
 public:
  UnitParser(std::string_view unit, std::string_view whole) : s_(unit), whole_(whole) {}

  Unit parse() {
    skip_space();
    if (at_end()) return {};
    Unit u = expression();
    skip_space();
    if (!at_end()) {
      if (s_[pos_] == ')') fail("unmatched ')'");
      fail("expected '*', '\u00b7' or '/' before '" + std::string(s_.substr(pos_)) + "'");
    }
    return u;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw UnitError(what + " in '" + std::string(whole_) + "'");
  }
  bool at_end() const { return pos_ >= s_.size(); }
  void skip_space() {
    while (!at_end() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool starts_with(std::string_view t) const { return s_.substr(pos_).starts_with(t); }

  // Returns 0 when no operator follows, otherwise '*' or '/'.
  char take_operator() {
    skip_space();
    if (at_end()) return 0;
    if (s_[pos_] == '*') {
      ++pos_;
      return '*';
    }
    if (s_[pos_] == '/') {
      ++pos_;
      return '/';
    }
    for (std::string_view dot : {"\u00b7", "\u22c5"}) {  // middle dot, dot operator
      if (starts_with(dot)) {
        pos_ += dot.size();
        return '*';
      }
    }
    return 0;
  }

  Unit expression() {
    Unit u = power();
    for (;;) {
      const std::size_t before = pos_;
      const char op = take_operator();
      if (op == 0) {
        pos_ = before;
        return u;
      }
      skip_space();
      if (at_end()) fail(std::string("nothing after '") + op + "'");
      const Unit rhs = power();
      if (op == '*') {
        u.factor *= rhs.factor;
        u.dim = u.dim * rhs.dim;
      } else {
        u.factor /= rhs.factor;
        u.dim = u.dim / rhs.dim;
      }
    }
  }

  Unit power() {
    Unit u = factor();
    int n = 1;
    if (!at_end() && s_[pos_] == '^') {
      ++pos_;
      const char* first = s_.data() + pos_;
      const char* last = s_.data() + s_.size();
      auto [ptr, ec] = std::from_chars(first, last, n);
      if (ec != std::errc() || ptr == first) fail("expected an integer power after '^'");
      pos_ += static_cast<std::size_t>(ptr - first);
    } else if (starts_with("\u00b2")) {
      pos_ += 2;
      n = 2;
    } else if (starts_with("\u00b3")) {
      pos_ += 2;
      n = 3;
    }
    if (n != 1) {
      u.factor = std::pow(u.factor, n);
      u.dim = u.dim.pow(n);
    }
    if (!at_end() && s_[pos_] >= '0' && s_[pos_] <= '9') {
      fail("unexpected digit after a unit; write powers with '^', e.g. 'mm^3'");
    }
    return u;
  }

  Unit factor() {
    skip_space();
    if (at_end()) fail("missing unit");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      Unit u = expression();
      skip_space();
      if (at_end() || s_[pos_] != ')') fail("missing ')'");
      ++pos_;
      return u;
    }
    if (c == '1') {  // "1/s"
      ++pos_;
      return {};
    }
    return symbol();
  }

  static bool is_letter_at(std::string_view s, std::size_t i, std::size_t* len) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) {
      *len = 1;
      return true;
    }
    for (std::string_view mu : {"\u00b5", "\u03bc"}) {
      if (s.substr(i).starts_with(mu)) {
        *len = mu.size();
        return true;
      }
    }
    return false;
  }

  Unit symbol() {
    // '%' and '°' stand alone; otherwise a symbol is a maximal run of letters.
    std::string_view sym;
    if (s_[pos_] == '%') {
      sym = s_.substr(pos_, 1);
    } else if (starts_with("\u00b0")) {
      sym = s_.substr(pos_, 2);
    } else {
      std::size_t end = pos_;
      std::size_t len = 0;
      while (end < s_.size() && is_letter_at(s_, end, &len)) end += len;
      if (end == pos_) {
        fail("unexpected '" + std::string(s_.substr(pos_, 1)) + "'; known units: " + known_units());
      }
      sym = s_.substr(pos_, end - pos_);
    }
    pos_ += sym.size();
    if (auto u = resolve(sym)) return *u;
    throw UnitError("unknown unit '" + std::string(sym) + "' in '" + std::string(whole_) +
                    "'; known units: " + known_units());
  }

  // Exact symbols first, so "m", "min", "Pa" are never read as prefixed units; then
  // prefix + prefixable base ("mm", "ms", "mPa", "kg", "µm").
  static std::optional<Unit> resolve(std::string_view sym) {
    for (const auto& b : kBaseUnits) {
      if (b.symbol == sym) return Unit{b.factor, b.dim};
    }
    for (const auto& p : kPrefixes) {
      if (!sym.starts_with(p.symbol)) continue;
      const std::string_view rest = sym.substr(p.symbol.size());
      for (const auto& b : kBaseUnits) {
        if (b.prefixable && b.symbol == rest) return Unit{p.factor * b.factor, b.dim};
      }
    }
    return std::nullopt;
  }

  std::string_view s_;
  std::string_view whole_;
  std::size_t pos_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace
}  // namespace internal

Unit parse_unit(std::string_view text) {
  return internal::UnitParser(internal::trim(text), text).parse();
}

Quantity parse_quantity(std::string_view text) {
  const std::string_view t = internal::trim(text);
  if (t.empty()) throw UnitError("empty quantity; expected a number and a unit, e.g. '10 mm'");
  std::string_view num = t;
  if (num.front() == '+') num.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(num.data(), num.data() + num.size(), value);
  if (ec == std::errc::result_out_of_range) {
    throw UnitError("number out of range in '" + std::string(text) + "'");
  }
  if (ec != std::errc() || ptr == num.data()) {
    throw UnitError("expected a number before the unit in '" + std::string(text) + "'");
  }
  if (!std::isfinite(value)) throw UnitError("not a finite number: '" + std::string(text) + "'");
  const std::string_view rest = num.substr(static_cast<std::size_t>(ptr - num.data()));
  const Unit u = internal::UnitParser(internal::trim(rest), text).parse();
  return {value * u.factor, u.dim};
}

std::string dimension_name(const Dimension& dim) {
  if (const auto* n = internal::find_named(dim)) return std::string(n->name);
  return internal::formula(dim, false);
}

std::string dimension_noun(const Dimension& dim) {
  if (const auto* n = internal::find_named(dim)) return std::string(n->noun);
  return "a quantity of dimension " + internal::formula(dim, false);
}

std::string si_unit(const Dimension& dim) {
  if (const auto* n = internal::find_named(dim)) return std::string(n->si);
  return internal::formula(dim, true);
}

std::string known_units() {
  return "m, g, s, N, Pa, rad (with prefixes p n u/\u00b5 m c k M G), min, h, deg (\u00b0), %; "
         "combined with '*' or '\u00b7', '/' and powers '^2'";
}

}  // namespace mushy
