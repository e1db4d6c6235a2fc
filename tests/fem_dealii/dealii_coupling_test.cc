// Two-way coupling with the deal.II capsule, through the orchestrator and real services: with a
// very stiff liquid the result is the one-way result (models.md section 7), and a softer liquid
// departs from it the way its compliance says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/e2e/run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::max_abs_difference;
using results::testing::read_all;

// The deal.II case shortened: 60 grains, 3 increments to 3 %, 1 mm elements.
std::string dealii(const std::filesystem::path& out, const std::string& mode, double k_mpa) {
  char b[400];
  std::snprintf(b, sizeof b,
                " --set liquid.cavity_bulk_modulus=%gMPa --set run.mode=%s --set grains.count=60 "
                "--set stroke.final_reduction=3%% --set stroke.increments=3 "
                "--set fem.element_size=1mm --set output.frames_at=[0%%] --set output.plots=false",
                k_mpa, mode.c_str());
  return "run " + (kSource / "cases/plane_strain_capsule.toml").string() +
         " --set run.output_dir=" + out.string() + b;
}

struct Series {
  std::vector<double> coords, pressure, volume, iterations, converged;
};

Series read_run(const std::filesystem::path& dir,
                const std::string& name = "plane_strain_capsule") {
  const auto h5 = dir / name / "results.h5";
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << h5;
  Series s{read_all(f, "/interface/coords"), read_all(f, "/metrics/magnet_pressure"),
           read_all(f, "/metrics/magnet_volume"), read_all(f, "/metrics/coupling_iterations"),
           read_all(f, "/metrics/coupling_converged")};
  H5Fclose(f);
  return s;
}

// Converged, the volume error is e = (p_c − p)(1 − φ)/K (the DEM's pressure p_c − K e/(1 − φ)
// meets the capsule's p). With K = 1e16 Pa, |p_c − p| < 1 GPa (the fast grains' contact
// pressure is mostly inertial) and 1 − φ = 0.2: |e| < 2e-8, so nodes differ from the
// volume-holding one-way run by less than ~e × w = 2e-8 h (allowed 1e-7 h) and the pressure by
// the capsule's response to that volume error and the coupling tolerance (allowed 1 %).
TEST(DealiiCoupling, StiffLiquidReproducesTheOneWayResult) {
  const auto one = scratch("dealii_tw_oneway"), two = scratch("dealii_tw_implicit");
  const Outcome a = run(dealii(one, "one-way", 1e10));
  ASSERT_EQ(a.status, 0) << a.output;
  const Outcome b = run(dealii(two, "two-way-implicit", 1e10));
  ASSERT_EQ(b.status, 0) << b.output;
  const Series s1 = read_run(one), s2 = read_run(two);
  const double worst = max_abs_difference(s1.coords, s2.coords);
  EXPECT_LT(worst / 10e-3, 1e-7) << "largest node difference " << worst << " m";
  ASSERT_EQ(s2.pressure.size(), 4u);
  for (std::size_t k = 1; k < 4; ++k) {
    EXPECT_NEAR(s2.pressure[k] / s1.pressure[k], 1.0, 0.01) << "increment " << k;
    EXPECT_EQ(s2.converged[k], 1.0) << k;
    std::printf("increment %zu: one-way %.4f MPa, two-way %.4f MPa, %g iterates\n", k,
                1e-6 * s1.pressure[k], 1e-6 * s2.pressure[k], s2.iterations[k]);
  }
  std::printf("largest node difference %.3g m (%.3g of h)\n", worst, worst / 10e-3);
}

// A soft liquid (K = 50 MPa, 1 − φ = 0.2) cannot carry the capsule's pressure without losing
// volume: the magnet shrinks, by about (p_c − p)(1 − φ)/K once the pressure has built up.
TEST(DealiiCoupling, SoftLiquidDepartsFromTheVolumeHoldingResult) {
  const auto dir = scratch("dealii_tw_soft");
  const Outcome o = run(dealii(dir, "two-way-implicit", 50));
  ASSERT_EQ(o.status, 0) << o.output;
  const Series s = read_run(dir);
  const double e = s.volume.back() / s.volume.front() - 1.0;
  EXPECT_LT(e, -1e-4);  // it does depart from the volume-holding one-way result
  std::printf("soft liquid: volume change %.3g, magnet pressure %.3f MPa\n", e,
              1e-6 * s.pressure.back());
}

// Resume with the deal.II capsule: the FEM re-advanced through the recorded increments (with the
// recorded pressures) reproduces them exactly, so the resumed run is the uninterrupted one.
TEST(DealiiCoupling, KilledImplicitRunResumesToTheUninterruptedResult) {
  const auto whole = scratch("dealii_tw_whole"), broken = scratch("dealii_tw_broken");
  ASSERT_EQ(run(dealii(whole, "two-way-implicit", 1e10)).status, 0);
  const Outcome o =
      run(dealii(broken, "two-way-implicit", 1e10), "MUSHY_FAULT=dem_advance:3:kill:2");
  ASSERT_EQ(o.status, 1) << o.output;
  const Outcome r = run("resume " + (broken / "plane_strain_capsule").string() +
                        " --set output.progress=true");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed after increment 2 of 3 (the FEM re-advanced to it, largest "
                          "node difference 0 m)"),
            std::string::npos)
      << r.output;
  const Series a = read_run(whole), b = read_run(broken);
  // Bit for bit, row 0's NaN (no coupling at the setup) matching NaN.
  EXPECT_TRUE(results::testing::same_values(a.coords, b.coords));
  EXPECT_TRUE(results::testing::same_values(a.pressure, b.pressure));
  EXPECT_TRUE(results::testing::same_values(a.iterations, b.iterations));
}

// The shipped two-way case, shortened: it runs, every increment converges, the summary says how.
TEST(DealiiCoupling, ShippedTwoWayCaseRunsShortened) {
  const auto dir = scratch("dealii_tw_shipped");
  const Outcome o = run("run " + (kSource / "cases/two_way_capsule_dealii.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set grains.count=60 --set stroke.final_reduction=3% "
                        "--set stroke.increments=3 --set fem.element_size=1mm "
                        "--set output.frames_at=[0%,3%]");
  ASSERT_EQ(o.status, 0) << o.output;
  const auto run_dir = dir / "two_way_capsule_dealii";
  const Series s = read_run(dir, "two_way_capsule_dealii");
  for (std::size_t k = 1; k < s.converged.size(); ++k) EXPECT_EQ(s.converged[k], 1.0) << k;
  std::ifstream in(run_dir / "summary.txt");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("Coupling (two-way-implicit"), std::string::npos) << summary;
  EXPECT_TRUE(std::filesystem::exists(run_dir / "load_stroke.png"));
}

}  // namespace
}  // namespace mushy::e2e
