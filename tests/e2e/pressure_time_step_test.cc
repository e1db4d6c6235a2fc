// Issue 13, defect 4: the liquid cells' pressures must not depend on the DEM time step. The 2D
// billet (cases/billet_discs_2d.toml, shortened) is run at time.safety 0.3 and 0.15 (the step
// halved) with the pressures integrated per unit time (liquid.pressure_time, the default) and
// per step (0, the thesis's literal reading); the mean cell pressure per increment is compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::read_all;

// /metrics/liquid_mean_pressure of the shortened billet at this safety and pressure_time.
std::vector<double> mean_pressures(const std::string& name, const std::string& safety,
                                   const std::string& pressure_time) {
  const auto dir = scratch("pressure_dt_" + name);
  const Outcome o = run("run " + (kSource / "cases/billet_discs_2d.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set grains.count=120 --set stroke.final_reduction=5% "
                        "--set stroke.increments=5 --set output.frames_at=[0%] --set time.safety=" +
                        safety + " --set \"liquid.pressure_time=" + pressure_time + "\"");
  EXPECT_EQ(o.status, 0) << o.output;
  if (o.status != 0) return {};
  H5File h5((dir / "billet_discs_2d/results.h5").string());
  auto p = read_all(h5.id(), "/metrics/liquid_mean_pressure");
  if (!p.empty()) p.erase(p.begin());  // the packed state: no cells yet (NaN)
  return p;
}

// max |p_0.15 − p_0.3| over the increments, relative to the peak |p_0.3|.
double relative_change(const std::vector<double>& coarse, const std::vector<double>& fine) {
  double peak = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < std::min(coarse.size(), fine.size()); ++i) {
    peak = std::max(peak, std::abs(coarse[i]));
    diff = std::max(diff, std::abs(fine[i] - coarse[i]));
  }
  return peak > 0.0 ? diff / peak : INFINITY;
}

// Measured (120 grains, 5 increments to 5 %): per time 0.37, per step 1.74. What remains per time
// is the grains' own sensitivity to the step (another trajectory), not the integration: the
// grow-relax packing is the same at both steps (identical packed centres), and a step 0.1 %
// shorter (safety 0.2997) moves the pressures by 0.62 of the peak; per step the pressure at 5 %
// grows threefold when the step halves.
constexpr double kTolerance = 0.5;

TEST(PressureTimeStep, HalvingTheStepKeepsTheBilletsPressuresPerTimeNotPerStep) {
  const auto t0 = mean_pressures("time_03", "0.3", "1e-5 s");
  const auto t1 = mean_pressures("time_015", "0.15", "1e-5 s");
  const auto s0 = mean_pressures("step_03", "0.3", "0 s");
  const auto s1 = mean_pressures("step_015", "0.15", "0 s");
  ASSERT_EQ(t0.size(), 5u);
  ASSERT_EQ(t1.size(), 5u);
  ASSERT_EQ(s0.size(), 5u);
  ASSERT_EQ(s1.size(), 5u);
  const double per_time = relative_change(t0, t1), per_step = relative_change(s0, s1);
  std::printf("max |dp| / peak on halving the step: per time %.3f, per step %.3f\n", per_time,
              per_step);
  EXPECT_LT(per_time, kTolerance);
  EXPECT_GT(per_step, kTolerance) << "the per-step reading no longer depends on the step?";
}

}  // namespace
}  // namespace mushy::e2e
