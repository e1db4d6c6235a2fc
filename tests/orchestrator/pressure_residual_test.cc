// The converged test of implicit coupling: the DEM's answer against the pressure the FEM took.
#include "orchestrator/coupling/pressure_residual.h"

#include <gtest/gtest.h>

#include <cmath>

#include "orchestrator/setup/case_setup.h"

namespace mushy::orchestrator {
namespace {

// The shipped tolerances, as a case without [coupling] gets them.
CouplingSettings shipped() {
  const std::string toml = R"(
[run]
name = "residual_test"
mode = "two-way-implicit"
[geometry]
magnet_width = "4 mm"
magnet_height = "5 mm"
[stroke]
final_reduction = "20 %"
increments = 4
[grains]
count = 20
[output]
frames_at = ["0 %", "20 %"]
[liquid]
cavity_bulk_modulus = "40000 MPa"
)";
  return make_run_settings(Case::from_string(toml, "residual_test.toml", {})).coupling;
}

bool converged(const std::vector<double>& x, const std::vector<double>& y) {
  const CouplingSettings cs = shipped();
  return pressure_residual(x, y).within(cs.pressure_abs_tolerance, cs.pressure_tolerance);
}

TEST(PressureResidual, TheShippedTolerancesAreAbsoluteAndRelativeToThePressureTaken) {
  const CouplingSettings cs = shipped();
  EXPECT_DOUBLE_EQ(cs.pressure_tolerance, 1e-2);
  EXPECT_DOUBLE_EQ(cs.pressure_abs_tolerance, 0.1e6);
}

// The issue's case: the DEM's contact and liquid parts are ~1 GPa (inertial contacts in a fast
// stroke), the net pressure the capsule takes is 20 MPa and the DEM asks for 25 MPa. The old
// measure, 5 MPa / max(1 MPa, |contact|, |liquid|, |y|) = 5 MPa / 1 GPa = 5e-3 < 1e-2, called
// this converged: a 25 % error of the capsule's pressure. Against the pressure taken it is not.
TEST(PressureResidual, AQuarterOfTheNetPressureIsNotConvergedWhateverTheParts) {
  const PressureResidual r = pressure_residual({20e6}, {25e6});
  EXPECT_DOUBLE_EQ(r.difference, 5e6);
  EXPECT_DOUBLE_EQ(r.taken, 20e6);
  EXPECT_DOUBLE_EQ(r.relative(), 0.25);
  EXPECT_FALSE(converged({20e6}, {25e6}));
  // The tolerance at 20 MPa: 0.1 MPa + 1e-2 × 20 MPa = 0.3 MPa, on either side.
  EXPECT_TRUE(converged({20e6}, {20.29e6}));
  EXPECT_TRUE(converged({20e6}, {19.71e6}));
  EXPECT_FALSE(converged({20e6}, {20.31e6}));
  EXPECT_FALSE(converged({20e6}, {19.69e6}));
}

// Near zero pressure the absolute part decides, so a vanishing pressure is not asked to be met
// exactly; the relative residual is then infinite, never NaN.
TEST(PressureResidual, NearZeroTheAbsoluteToleranceDecides) {
  EXPECT_TRUE(converged({0.0}, {0.09e6}));
  EXPECT_FALSE(converged({0.0}, {0.11e6}));
  EXPECT_TRUE(std::isinf(pressure_residual({0.0}, {0.09e6}).relative()));
  EXPECT_EQ(pressure_residual({0.0}, {0.0}).relative(), 0.0);
  EXPECT_TRUE(pressure_residual({0.0}, {0.0}).within(0.0, 1e-2));
}

// Per segment: the largest difference against the largest pressure taken (a segment carrying
// little pressure is not held to a tighter tolerance of its own).
TEST(PressureResidual, PerSegmentTheLargestDifferenceAgainstTheLargestPressure) {
  const PressureResidual r = pressure_residual({10e6, -40e6, 5e6}, {10.1e6, -40.3e6, 5.2e6});
  EXPECT_NEAR(r.difference, 0.3e6, 1e-6);
  EXPECT_DOUBLE_EQ(r.taken, 40e6);
  EXPECT_TRUE(r.within(0.1e6, 1e-2));  // 0.3 MPa <= 0.1 + 0.4 MPa
  EXPECT_FALSE(r.within(0.0, 5e-3));   // 0.3 MPa > 0.2 MPa
  EXPECT_THROW(pressure_residual({1.0, 2.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(pressure_residual({}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mushy::orchestrator
