#pragma once
// Units of case files. Case files carry units as the thesis writes them ("65 MN/mm",
// "0.00786 g/mm^3", "8 mPa·s"); everything is converted once, at load time, to the internal
// system (SI: kg, m, s, N, Pa; angles in rad; percentages as fractions) and never mixed inside
// the engines.
//
// Grammar of a quantity:   number [unit]
//   unit   := factor (('*' | '·' | '/') factor)*     left to right: a/b/c = a/(b c), a/b*c = (a/b)
//   c factor := ('1' | symbol | '(' unit ')') ['^' [-]digits | '²' | '³'] symbol := [prefix] base,
//   base in m g s N Pa rad (prefixable) and min h deg ° % (not) prefix := p n u µ m c k M G
#include <stdexcept>
#include <string>
#include <string_view>

namespace mushy {

// Exponents of the base dimensions. Angle and percent are carried as dimensions of their own
// so that "2.5 deg" cannot be given where a fraction is expected, nor "80 %" for an angle.
struct Dimension {
  int mass = 0;
  int length = 0;
  int time = 0;
  int angle = 0;
  int percent = 0;

  friend constexpr bool operator==(const Dimension&, const Dimension&) = default;
  constexpr Dimension operator*(const Dimension& o) const {
    return {mass + o.mass, length + o.length, time + o.time, angle + o.angle, percent + o.percent};
  }
  constexpr Dimension operator/(const Dimension& o) const {
    return {mass - o.mass, length - o.length, time - o.time, angle - o.angle, percent - o.percent};
  }
  constexpr Dimension pow(int n) const {
    return {mass * n, length * n, time * n, angle * n, percent * n};
  }
  constexpr bool dimensionless() const { return *this == Dimension{}; }
};

namespace dims {
inline constexpr Dimension kDimensionless{};
inline constexpr Dimension kMass{1, 0, 0};
inline constexpr Dimension kLength{0, 1, 0};
inline constexpr Dimension kTime{0, 0, 1};
inline constexpr Dimension kArea{0, 2, 0};
inline constexpr Dimension kVolume{0, 3, 0};
inline constexpr Dimension kFrequency{0, 0, -1};
inline constexpr Dimension kSpeed{0, 1, -1};
inline constexpr Dimension kAcceleration{0, 1, -2};
inline constexpr Dimension kForce{1, 1, -2};
inline constexpr Dimension kStiffness{1, 0, -2};  // force / length
inline constexpr Dimension kPressure{1, -1, -2};
inline constexpr Dimension kEnergy{1, 2, -2};
inline constexpr Dimension kDensity{1, -3, 0};
inline constexpr Dimension kViscosity{1, -1, -1};  // dynamic: pressure × time
inline constexpr Dimension kAngle{0, 0, 0, 1, 0};
inline constexpr Dimension kPercent{0, 0, 0, 0, 1};
}  // namespace dims

// A unit expression: value_in_si = value_in_unit × factor.
struct Unit {
  double factor = 1.0;
  Dimension dim;
};

// A value converted to SI (percent: a fraction, 80 % -> 0.8; angle: rad).
struct Quantity {
  double si = 0.0;
  Dimension dim;
};

class UnitError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// "65 MN/mm" -> {6.5e10, force/length}. A bare number is dimensionless. Throws UnitError.
Quantity parse_quantity(std::string_view text);
// "MN/mm" -> {1e9, force/length}; the empty string is dimensionless with factor 1.
Unit parse_unit(std::string_view text);

// "density", "force/length", "length", ... or a formula such as "mass·length^-4" when unnamed.
std::string dimension_name(const Dimension& dim);
// "a density", "a stiffness (force/length)", ... for messages saying what was expected.
std::string dimension_noun(const Dimension& dim);
// The SI unit of a dimension: "kg/m^3", "N/m", "Pa*s", "m/s", "rad", "" (dimensionless), ...
std::string si_unit(const Dimension& dim);
// The list of unit symbols and prefixes the parser knows, for error messages and help.
std::string known_units();

}  // namespace mushy
