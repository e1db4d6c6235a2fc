// Unit parser: SI values of every unit a case file may use, dimensions, and the errors.
#include "support/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace mushy {
namespace {

struct Expected {
  const char* text;
  double si;
  Dimension dim;
};

class SiValue : public ::testing::TestWithParam<Expected> {};

TEST_P(SiValue, MatchesToTwelveDigits) {
  const Expected& e = GetParam();
  const Quantity q = parse_quantity(e.text);
  EXPECT_NEAR(q.si, e.si, 1e-12 * std::abs(e.si)) << e.text;
  EXPECT_EQ(q.dim, e.dim) << e.text << ": got " << dimension_name(q.dim);
}

constexpr double kPi = std::numbers::pi;

INSTANTIATE_TEST_SUITE_P(
    Units, SiValue,
    ::testing::Values(
        // The thesis's own notation (models.md section 8).
        Expected{"65 MN/mm", 6.5e10, dims::kStiffness},
        Expected{"15 MN/mm", 1.5e10, dims::kStiffness},
        Expected{"0.00786 g/mm^3", 7860.0, dims::kDensity},
        Expected{"0.0069 g/mm^3", 6900.0, dims::kDensity},
        Expected{"0.00786 g/mm\u00b3", 7860.0, dims::kDensity},
        Expected{"8 mPa*s", 8e-3, dims::kViscosity},
        Expected{"8 mPa\u00b7s", 8e-3, dims::kViscosity},
        Expected{"8 mPa \u00b7 s", 8e-3, dims::kViscosity}, Expected{"1 mm/s", 1e-3, dims::kSpeed},
        Expected{"80 %", 0.8, dims::kPercent}, Expected{"80%", 0.8, dims::kPercent},
        Expected{"2.5 deg", 2.5 * kPi / 180, dims::kAngle},
        Expected{"2.5\u00b0", 2.5 * kPi / 180, dims::kAngle},
        Expected{"-2 deg", -2 * kPi / 180, dims::kAngle}, Expected{"10 um", 1e-5, dims::kLength},
        Expected{"10 \u00b5m", 1e-5, dims::kLength}, Expected{"10 \u03bcm", 1e-5, dims::kLength},
        // m / min / mm / ms / mPa: exact symbols before prefixes.
        Expected{"3 m", 3.0, dims::kLength}, Expected{"3 min", 180.0, dims::kTime},
        Expected{"3 mm", 3e-3, dims::kLength}, Expected{"3 ms", 3e-3, dims::kTime},
        Expected{"3 mPa", 3e-3, dims::kPressure}, Expected{"2 h", 7200.0, dims::kTime},
        Expected{"1 s", 1.0, dims::kTime}, Expected{"1 g", 1e-3, dims::kMass},
        Expected{"1 kg", 1.0, dims::kMass}, Expected{"1 Mg", 1e3, dims::kMass},
        Expected{"4 N", 4.0, dims::kForce}, Expected{"4 kN", 4e3, dims::kForce},
        Expected{"4 Pa", 4.0, dims::kPressure}, Expected{"4 GPa", 4e9, dims::kPressure},
        Expected{"1 rad", 1.0, dims::kAngle}, Expected{"5 mrad", 5e-3, dims::kAngle},
        Expected{"7 cm", 7e-2, dims::kLength}, Expected{"7 km", 7e3, dims::kLength},
        Expected{"7 nm", 7e-9, dims::kLength}, Expected{"7 pm", 7e-12, dims::kLength},
        Expected{"7 ns", 7e-9, dims::kTime}, Expected{"7 us", 7e-6, dims::kTime},
        // General expressions.
        Expected{"3 kg*m/s^2", 3.0, dims::kForce}, Expected{"3 kg/m/s", 3.0, dims::kViscosity},
        Expected{"2 N/mm^2", 2e6, dims::kPressure}, Expected{"2 m/s/s", 2.0, dims::kAcceleration},
        Expected{"2 m*s^-2", 2.0, dims::kAcceleration}, Expected{"5 1/s", 5.0, dims::kFrequency},
        Expected{"2 (mm/s)^2", 2e-6, Dimension{0, 2, -2}}, Expected{"1 N*mm", 1e-3, dims::kEnergy},
        Expected{"1e-3 m", 1e-3, dims::kLength}, Expected{"+5 mm", 5e-3, dims::kLength},
        Expected{"-5 mm", -5e-3, dims::kLength}, Expected{"  12.5   mm  ", 12.5e-3, dims::kLength},
        Expected{"3.5", 3.5, dims::kDimensionless},
        Expected{"1e-10", 1e-10, dims::kDimensionless}));

TEST(ParseUnit, EmptyIsDimensionlessOne) {
  const Unit u = parse_unit("");
  EXPECT_EQ(u.factor, 1.0);
  EXPECT_TRUE(u.dim.dimensionless());
}

TEST(ParseUnit, PrefixedPowerAppliesToThePrefix) {
  // mm^3 is (1e-3 m)^3, not 1e-3 m^3.
  EXPECT_NEAR(parse_unit("mm^3").factor, 1e-9, 1e-21);
  EXPECT_EQ(parse_unit("mm^3").dim, dims::kVolume);
}

TEST(ParseUnit, LeftToRightDivision) {
  // a/b*c = (a/b)*c: kg/m*s is kg*s/m, not kg/(m*s).
  EXPECT_EQ(parse_unit("kg/m*s").dim, (Dimension{1, -1, 1}));
}

struct Bad {
  const char* text;
  const char* fragment;
};

class UnitErrors : public ::testing::TestWithParam<Bad> {};

TEST_P(UnitErrors, NamesTheProblem) {
  const Bad& b = GetParam();
  try {
    parse_quantity(b.text);
    FAIL() << "'" << b.text << "' parsed";
  } catch (const UnitError& e) {
    EXPECT_NE(std::string(e.what()).find(b.fragment), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << b.fragment;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Units, UnitErrors,
    ::testing::Values(Bad{"65 MNmm", "unknown unit 'MNmm' in '65 MNmm'; known units: m, g, s"},
                      Bad{"5 kmin", "unknown unit 'kmin'"},  // min takes no prefix
                      Bad{"5 Mdeg", "unknown unit 'Mdeg'"}, Bad{"5 inch", "unknown unit 'inch'"},
                      Bad{"5 mm3", "write powers with '^'"}, Bad{"5 m s", "expected '*'"},
                      Bad{"5 mm/", "nothing after '/'"}, Bad{"5 (mm", "missing ')'"},
                      Bad{"5 mm)", "unmatched ')'"}, Bad{"5 mm^x", "integer power"},
                      Bad{"mm", "expected a number"}, Bad{"", "empty quantity"},
                      Bad{"nan m", "not a finite number"}, Bad{"inf", "not a finite number"},
                      Bad{"5 m#", "before '#'"}, Bad{"5 #", "unexpected '#'"},
                      Bad{"1e999 m", "out of range"}));

TEST(DimensionNames, NamedAndFormula) {
  EXPECT_EQ(dimension_name(parse_unit("MN/mm").dim), "force/length");
  EXPECT_EQ(dimension_name(dims::kDensity), "density");
  EXPECT_EQ(dimension_noun(dims::kDensity), "a density");
  EXPECT_EQ(dimension_name(parse_unit("kg/m^4").dim), "mass\u00b7length^-4");
  EXPECT_EQ(si_unit(dims::kViscosity), "Pa*s");
  EXPECT_EQ(si_unit(Dimension{1, -4, 0}), "kg*m^-4");
}

TEST(DimensionAlgebra, AngleAndPercentAreNotPlainNumbers) {
  EXPECT_FALSE(parse_quantity("80 %").dim.dimensionless());
  EXPECT_FALSE(parse_quantity("1 rad").dim.dimensionless());
  EXPECT_NE(parse_quantity("80 %").dim, parse_quantity("1 rad").dim);
  // rad/s is an angular velocity, not a frequency.
  EXPECT_NE(parse_unit("rad/s").dim, dims::kFrequency);
  EXPECT_EQ(dims::kForce / dims::kLength, dims::kStiffness);
  EXPECT_EQ(dims::kPressure * dims::kTime, dims::kViscosity);
}

}  // namespace
}  // namespace mushy
