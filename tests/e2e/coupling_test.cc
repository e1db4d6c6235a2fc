// Two-way coupling end to end: the orchestrator and the real services, in every coupling mode,
// on the small capsule case with the kinematic backend (the deal.II counterpart is in
// tests/fem_dealii/dealii_case_test.cc).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "proto/wire/child_process.h"
#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::max_abs_difference;
using results::testing::read_all;
using results::testing::same_values;
using results::testing::string_attr;

const std::string kSmall = (kSource / "cases/tests/small_capsule.toml").string();

// The small case, with the magnet's liquid as a body of bulk modulus K (MPa) and a viscous
// kinematic capsule: per increment (Δt = 5 ms) the fixed-point map p → DEM(FEM(p)) has the slope
// s = K Δt / ((1 − φ) μ) = K × 1.67e-12 / Pa (φ = 0.7, μ = 1e10 Pa s).
std::string small(const std::filesystem::path& out, const std::string& mode, double k_mpa) {
  char b[160];
  std::snprintf(b, sizeof b, " --set liquid.cavity_bulk_modulus=%gMPa --set run.mode=%s", k_mpa,
                mode.c_str());
  return "run " + kSmall + " --set run.output_dir=" + out.string() + b;
}

double sum_from_row1(const std::vector<double>& v) {
  double s = 0.0;
  for (std::size_t i = 1; i < v.size(); ++i) s += v[i];
  return s;
}

// The central test of two-way coupling: with a very stiff liquid the magnet keeps its volume,
// so the two-way result is the one-way result. Converged, the DEM's pressure p_c − K e/(1 − φ)
// equals the pressure p the capsule takes, so the volume error is e = (p_c − p)(1 − φ)/K, and
// the capsule answers the change of e with p − p_hold = (Δp_c − Δp)/s. In this small, fast case
// the grains' contact pressure p_c is mostly inertial (mass scaling 1e8): up to ~900 MPa,
// changing by ~700 MPa between increments. With K = 1e16 Pa (s ≈ 1.7e4): |e| < 3e-8, so nodes
// move by less than e w/2 = 3e-11 m (allowed 1e-7 h = 2e-10 m), and |p − p_hold| < 0.05 MPa
// (allowed 1 % of 20 MPa). A liquid 1000× softer misses by 100× more (see the note).
TEST(TwoWayCoupling, StiffLiquidReproducesTheOneWayResult) {
  const auto one = scratch("tw_oneway"), two = scratch("tw_implicit");
  const Outcome a = run(small(one, "one-way", 1e10));
  ASSERT_EQ(a.status, 0) << a.output;
  const Outcome b = run(small(two, "two-way-implicit", 1e10));
  ASSERT_EQ(b.status, 0) << b.output;
  H5File h1((one / "small_capsule/results.h5").string());
  H5File h2((two / "small_capsule/results.h5").string());
  const double worst = max_abs_difference(read_all(h1.id(), "/interface/coords"),
                                          read_all(h2.id(), "/interface/coords"));
  EXPECT_LT(worst / 2e-3, 1e-7) << "largest node difference " << worst << " m";
  EXPECT_GT(worst, 0.0);  // the FEM did take the DEM's pressure
  const auto p1 = read_all(h1.id(), "/metrics/magnet_pressure");
  const auto p2 = read_all(h2.id(), "/metrics/magnet_pressure");
  ASSERT_EQ(p2.size(), 5u);
  for (std::size_t k = 1; k < p2.size(); ++k) EXPECT_NEAR(p2[k] / p1[k], 1.0, 0.01) << k;
  const auto v = read_all(h2.id(), "/metrics/magnet_volume");
  for (double x : v) EXPECT_NEAR(x / v.front(), 1.0, 1e-7);
  // Every increment converged, and the record says how.
  const auto conv = read_all(h2.id(), "/metrics/coupling_converged");
  for (std::size_t k = 1; k < conv.size(); ++k) EXPECT_EQ(conv[k], 1.0) << k;
  EXPECT_TRUE(std::isnan(read_all(h1.id(), "/metrics/coupling_iterations").back()));
  EXPECT_EQ(string_attr(h2.id(), "/", "mode"), "two-way-implicit");
}

// The same limit at the shipped bulk modulus (40 GPa, cases/two_way_capsule_dealii.toml), where
// the liquid gives way: the kinematic capsule takes the DEM's pressure (mostly inertial here, up
// to ~800 MPa against the one-way run's 20 MPa holding pressure) and swells by the little the
// liquid lets it, s ≈ 0.07. Measured (this test's runs): largest node difference 6.2e-7 m
// = 3.1e-4 h, |ΔA| ≤ 1.2e-3, magnet volume 1 + 5.0e-4 after 4 increments; the bounds below are
// those with a margin of about 2.5. Each increment's last iterate meets the converged test
// against the pressure the FEM took, as /coupling records it.
TEST(TwoWayCoupling, AtTheShippedBulkModulusTwoWayStaysCloseToOneWay) {
  const auto one = scratch("tw_shipped_oneway"), two = scratch("tw_shipped_implicit");
  const Outcome a = run(small(one, "one-way", 40000));
  ASSERT_EQ(a.status, 0) << a.output;
  const Outcome b = run(small(two, "two-way-implicit", 40000));
  ASSERT_EQ(b.status, 0) << b.output;
  H5File h1((one / "small_capsule/results.h5").string());
  H5File h2((two / "small_capsule/results.h5").string());
  const double worst = max_abs_difference(read_all(h1.id(), "/interface/coords"),
                                          read_all(h2.id(), "/interface/coords"));
  EXPECT_LT(worst / 2e-3, 8e-4) << "largest node difference " << worst << " m";
  EXPECT_GT(worst, 0.0);  // the FEM did take the DEM's pressure
  const auto a1 = read_all(h1.id(), "/metrics/alignment");
  const auto a2 = read_all(h2.id(), "/metrics/alignment");
  ASSERT_EQ(a2.size(), 5u);
  for (std::size_t k = 1; k < a2.size(); ++k) EXPECT_NEAR(a2[k], a1[k], 3e-3) << k;
  const auto v = read_all(h2.id(), "/metrics/magnet_volume");
  for (double x : v) EXPECT_NEAR(x / v.front(), 1.0, 1.3e-3);
  // The record: per increment the pressure taken (/coupling/pressure) and, per iterate,
  // increment, iterate, |Δp|/p, displacement change, |Δp| in Pa (/coupling/history).
  const auto conv = read_all(h2.id(), "/metrics/coupling_converged");
  const auto its = read_all(h2.id(), "/metrics/coupling_iterations");
  const auto taken = read_all(h2.id(), "/coupling/pressure");
  const auto hist = read_all(h2.id(), "/coupling/history");
  ASSERT_EQ(taken.size(), 4u);
  ASSERT_EQ(hist.size() % 5, 0u);
  std::size_t row = 0;
  for (std::size_t k = 1; k < conv.size(); ++k) {
    EXPECT_EQ(conv[k], 1.0) << k;
    row += static_cast<std::size_t>(its[k]);
    ASSERT_LE(5 * row, hist.size());
    const double* last = &hist[5 * (row - 1)];
    EXPECT_EQ(last[0], static_cast<double>(k));
    const double p = std::abs(taken[k - 1]);
    EXPECT_LE(last[4], 0.1e6 + 1e-2 * p) << "increment " << k;  // the shipped tolerances
    EXPECT_NEAR(last[2], last[4] / p, 1e-12) << k;
  }
  EXPECT_EQ(5 * row, hist.size());
}

// Explicit coupling with a stiff liquid: the map's slope is s ≈ 170, so one exchange per
// increment amplifies the pressure error by s each increment: the run must stop with a
// numerical error (the kinematic capsule's volume leaves its range), not carry on.
TEST(TwoWayCoupling, ExplicitCouplingWithAStiffLiquidIsCaughtWhenItBlowsUp) {
  const auto dir = scratch("tw_explicit_stiff");
  const Outcome o = run(small(dir, "two-way-explicit", 1e8));
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("volume ratio"), std::string::npos) << o.output;
  // A soft liquid (s ≈ 0.003) is stable explicitly and close to implicit.
  const auto soft = scratch("tw_explicit_soft");
  const Outcome e = run(small(soft, "two-way-explicit", 2000));
  ASSERT_EQ(e.status, 0) << e.output;
  H5File h((soft / "small_capsule/results.h5").string());
  EXPECT_EQ(read_all(h.id(), "/metrics/coupling_iterations").back(), 1.0);
}

// Aitken and IQN-ILS against constant relaxation on a small case whose map has slope s ≈ 3:
// constant relaxation at ω = 0.2 contracts the error by |1 − ω (1 + s)| = 0.2 per iterate,
// Aitken (the secant method on one pressure) and IQN-ILS need about 3.
TEST(TwoWayCoupling, AcceleratedUpdatesNeedFewerIteratesThanConstantRelaxation) {
  std::map<std::string, double> iterates;
  for (const char* acc : {"constant", "aitken", "iqn-ils"}) {
    const auto dir = scratch(std::string("tw_acc_") + acc);
    const Outcome o = run(small(dir, "two-way-implicit", 1.8e6) +
                          " --set coupling.relaxation=0.2 --set coupling.pressure_tolerance=1e-4 "
                          "--set coupling.acceleration=" +
                          acc);
    ASSERT_EQ(o.status, 0) << acc << "\n" << o.output;
    H5File h((dir / "small_capsule/results.h5").string());
    iterates[acc] = sum_from_row1(read_all(h.id(), "/metrics/coupling_iterations"));
    const auto conv = read_all(h.id(), "/metrics/coupling_converged");
    for (std::size_t k = 1; k < conv.size(); ++k) EXPECT_EQ(conv[k], 1.0) << acc << " " << k;
  }
  EXPECT_LT(iterates["aitken"], iterates["constant"]);
  EXPECT_LT(iterates["iqn-ils"], iterates["constant"]);
  EXPECT_LE(iterates["aitken"], 4 * 5.0);  // 4 increments
  std::printf("iterates over 4 increments: constant %g, aitken %g, iqn-ils %g\n",
              iterates["constant"], iterates["aitken"], iterates["iqn-ils"]);
}

// A pressure per interface segment: IQN-ILS converges on it, and the length-weighted mean the
// capsule answers to is the mean-pressure run's.
TEST(TwoWayCoupling, PressurePerSegmentConvergesWithIqnIls) {
  const auto seg = scratch("tw_segments"), mean = scratch("tw_mean");
  const Outcome a = run(small(seg, "two-way-implicit", 1e10) +
                        " --set coupling.pressure=segments --set coupling.acceleration=iqn-ils");
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(run(small(mean, "two-way-implicit", 1e10)).status, 0);
  H5File hs((seg / "small_capsule/results.h5").string());
  H5File hm((mean / "small_capsule/results.h5").string());
  const auto ps = read_all(hs.id(), "/metrics/magnet_pressure");
  const auto pm = read_all(hm.id(), "/metrics/magnet_pressure");
  for (std::size_t k = 1; k < ps.size(); ++k) EXPECT_NEAR(ps[k] / pm[k], 1.0, 0.02) << k;
  // /coupling/pressure holds one pressure per segment (4 sides × 16 nodes).
  EXPECT_EQ(read_all(hs.id(), "/coupling/pressure").size(), 4u * 64u);
}

// Strict settings that cannot be met: the run stops at increment 1 naming it and the residual
// history, and results.h5 keeps the setup; allowed to go on, the run completes, flagged.
TEST(TwoWayCoupling, NonConvergenceFailsWithTheResidualHistoryUnlessAllowed) {
  const auto dir = scratch("tw_strict");
  const std::string strict =
      " --set coupling.max_iterations=2 --set coupling.acceleration=constant "
      "--set coupling.relaxation=0.05 --set coupling.pressure_tolerance=1e-9 "
      "--set coupling.pressure_abs_tolerance=0MPa";
  const Outcome o = run(small(dir, "two-way-implicit", 1e7) + strict);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("increment 1: the implicit coupling did not converge in 2 iterates"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("residual per iterate: 1: "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("coupling.on_no_convergence = continue"), std::string::npos);
  {
    H5File h((dir / "small_capsule/results.h5").string());
    EXPECT_EQ(string_attr(h.id(), "/", "status").rfind("failed: ", 0), 0u);
    EXPECT_EQ(read_all(h.id(), "/metrics/alignment").size(), 1u);
  }
  const auto go_on = scratch("tw_strict_continue");
  const Outcome c = run(small(go_on, "two-way-implicit", 1e7) + strict +
                        " --set coupling.on_no_convergence=continue");
  ASSERT_EQ(c.status, 0) << c.output;
  H5File h((go_on / "small_capsule/results.h5").string());
  const auto conv = read_all(h.id(), "/metrics/coupling_converged");
  const auto its = read_all(h.id(), "/metrics/coupling_iterations");
  for (std::size_t k = 1; k < conv.size(); ++k) {
    EXPECT_EQ(conv[k], 0.0);
    EXPECT_EQ(its[k], 2.0);
  }
  std::ifstream summary(go_on / "small_capsule/summary.txt");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text.find("Coupling"), std::string::npos) << text;
}

// Killed in the middle of an implicit iterate (the DEM's second attempt at increment 3): a
// clean error, then `mushy resume` finishes, and the result is bit for bit the uninterrupted
// run's (timings aside).
TEST(TwoWayCoupling, KilledDuringAnIterateResumesToTheUninterruptedResult) {
  const auto whole = scratch("tw_whole"), broken = scratch("tw_broken");
  ASSERT_EQ(run(small(whole, "two-way-implicit", 1e7)).status, 0);
  const Outcome o = run(small(broken, "two-way-implicit", 1e7), "MUSHY_FAULT=dem_advance:3:kill:2");
  ASSERT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("dem_service"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("increment 3"), std::string::npos) << o.output;
  const auto run_dir = broken / "small_capsule";
  const Outcome r = run("resume " + run_dir.string() + " --set output.progress=true");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed after increment 2"), std::string::npos) << r.output;
  H5File a((whole / "small_capsule/results.h5").string());
  H5File b((run_dir / "results.h5").string());
  EXPECT_EQ(string_attr(b.id(), "/", "status"), "completed");
  for (const char* series :
       {"/metrics/alignment", "/metrics/mean_interface_pressure", "/metrics/magnet_pressure",
        "/metrics/kinetic_energy", "/metrics/coupling_iterations",
        "/metrics/coupling_pressure_residual", "/interface/coords", "/coupling/pressure",
        "/coupling/history", "/frames/frame_0002/position", "/frames/frame_0002/angle"})
    EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
  // Keys that would change the result cannot be changed on resume; a finished run is not resumed.
  const Outcome bad = run("resume " + run_dir.string() + " --set coupling.max_iterations=5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("only output.* and transport.*"), std::string::npos) << bad.output;
  const Outcome again = run("resume " + run_dir.string());
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.output.find("has completed"), std::string::npos) << again.output;
}

// Explicit runs resume from the DEM's last answer, kept in the checkpoint log.
TEST(TwoWayCoupling, KilledExplicitRunResumesToTheUninterruptedResult) {
  const auto whole = scratch("te_whole"), broken = scratch("te_broken");
  ASSERT_EQ(run(small(whole, "two-way-explicit", 2000)).status, 0);
  ASSERT_EQ(run(small(broken, "two-way-explicit", 2000), "MUSHY_FAULT=fem_advance:3:kill").status,
            1);
  const Outcome r = run("resume " + (broken / "small_capsule").string());
  ASSERT_EQ(r.status, 0) << r.output;
  H5File a((whole / "small_capsule/results.h5").string());
  H5File b((broken / "small_capsule/results.h5").string());
  for (const char* series : {"/metrics/alignment", "/metrics/magnet_pressure", "/interface/coords",
                             "/coupling/pressure"})
    EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
}

// One-way runs resume too (here pipelined, the FEM a step ahead when the DEM died).
TEST(TwoWayCoupling, KilledOneWayRunResumesToTheUninterruptedResult) {
  const auto whole = scratch("ow_whole"), broken = scratch("ow_broken");
  ASSERT_EQ(run("run " + kSmall + " --set run.output_dir=" + whole.string()).status, 0);
  const Outcome o = run("run " + kSmall + " --set run.output_dir=" + broken.string(),
                        "MUSHY_FAULT=dem_advance:4:kill");
  ASSERT_EQ(o.status, 1) << o.output;
  const Outcome r = run("resume " + (broken / "small_capsule").string());
  ASSERT_EQ(r.status, 0) << r.output;
  H5File a((whole / "small_capsule/results.h5").string());
  H5File b((broken / "small_capsule/results.h5").string());
  for (const char* series :
       {"/metrics/alignment", "/interface/coords", "/frames/frame_0002/position"})
    EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
}

// Issue 17: checkpoint.log held absolute paths, so a run folder moved (or copied) elsewhere
// could not resume ("state file '…/dem_state_1.bin': cannot open it"). Now the paths are the
// run folder's own; a log of before (absolute paths into the old place) still resumes.
TEST(TwoWayCoupling, MovedRunFolderResumesToTheUninterruptedResult) {
  const auto whole = scratch("mv_whole"), broken = scratch("mv_broken");
  const auto moved = scratch("mv_moved"), old_log = scratch("mv_old_log");
  ASSERT_EQ(run("run " + kSmall + " --set run.output_dir=" + whole.string()).status, 0);
  ASSERT_EQ(run("run " + kSmall + " --set run.output_dir=" + broken.string(),
                "MUSHY_FAULT=dem_advance:4:kill")
                .status,
            1);
  const auto from = broken / "small_capsule";
  std::ifstream in(from / "checkpoint.log");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(log.find(from.string()), std::string::npos) << log;
  EXPECT_NE(log.find("3 dem_state_1.bin "), std::string::npos) << log;
  // A copy whose log is written as before: absolute paths into the folder about to be moved.
  std::filesystem::copy(from, old_log / "small_capsule", std::filesystem::copy_options::recursive);
  {
    std::string absolute;
    std::istringstream lines(log);
    for (std::string line; std::getline(lines, line);) {
      const auto space = line.find(' ');
      absolute += line.substr(0, space + 1) + (from / "").string() + line.substr(space + 1) + "\n";
    }
    std::ofstream(old_log / "small_capsule/checkpoint.log", std::ios::trunc) << absolute;
  }
  std::filesystem::rename(from, moved / "small_capsule");
  // Where the run was made is now a file: resume checks the folder the run is in now.
  std::filesystem::remove_all(broken);
  std::ofstream(broken) << "not a folder";
  H5File a((whole / "small_capsule/results.h5").string());
  for (const auto& dir : {moved, old_log}) {
    const Outcome r = run("resume " + (dir / "small_capsule").string());
    ASSERT_EQ(r.status, 0) << dir << ": " << r.output;
    H5File b((dir / "small_capsule/results.h5").string());
    EXPECT_EQ(string_attr(b.id(), "/", "status"), "completed");
    for (const char* series :
         {"/metrics/alignment", "/interface/coords", "/frames/frame_0002/position"})
      EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series)))
          << dir << " " << series;
  }
}

// An FEM backend given as an endpoint of a process the test started, keyed the way a user keys
// one (`mushy keygen`, --keys, fem.keys): the run connects instead of starting one, and gets
// the result a child gives. Without the keys the service refuses the run (and logs it).
TEST(TwoWayCoupling, BackendGivenAsAnEndpointWorksAsAChildWould) {
  const auto keys = scratch("tw_endpoint_keys") / "k";
  const Outcome made = run("keygen " + keys.string());
  ASSERT_EQ(made.status, 0) << made.output;
  const auto log = scratch("tw_endpoint_log") / "fem.log";
  auto fem = wire::ChildProcess::spawn((kBin / "fem_kinematic").string(),
                                       {"--keys", (keys / "service.keys").string()}, log,
                                       std::chrono::seconds(20));
  const auto child = scratch("tw_child"), remote = scratch("tw_remote");
  ASSERT_EQ(run(small(child, "two-way-implicit", 1e7)).status, 0);
  const Outcome refused = run(small(scratch("tw_no_keys"), "two-way-implicit", 1e7) +
                              " --set fem.endpoint=" + fem.endpoint() +
                              " --set transport.liveness=\"3 s\" --set transport.retries=0");
  EXPECT_NE(refused.status, 0) << refused.output;
  EXPECT_NE(refused.output.find("check fem.keys"), std::string::npos) << refused.output;
  const Outcome o =
      run(small(remote, "two-way-implicit", 1e7) + " --set fem.endpoint=" + fem.endpoint() +
          " --set fem.keys=" + (keys / "client.keys").string() + " --set output.progress=true");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("fem_service (backend kinematic, pid " + std::to_string(fem.pid()) +
                          ") at " + fem.endpoint()),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(std::filesystem::exists(remote / "small_capsule/fem_service.log"));
  H5File a((child / "small_capsule/results.h5").string());
  H5File b((remote / "small_capsule/results.h5").string());
  for (const char* series : {"/metrics/alignment", "/interface/coords", "/coupling/pressure"})
    EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("refused a connection"), std::string::npos) << text;
}

// Implicit coupling converges on the default case (shortened like
// EndToEnd.DefaultCaseRunsShortened) with a liquid-metal bulk modulus and the default coupling
// settings.
TEST(TwoWayCoupling, ImplicitCouplingConvergesOnTheDefaultCase) {
  const auto dir = scratch("tw_default");
  const Outcome o =
      run("run " + (kSource / "cases/plane_strain_capsule_kinematic.toml").string() +
          " --set run.output_dir=" + dir.string() +
          " --set grains.count=60 --set stroke.final_reduction=4% --set stroke.increments=4 "
          "--set output.frames_at=[0%,4%] --set run.mode=two-way-implicit "
          "--set liquid.cavity_bulk_modulus=40000MPa");
  ASSERT_EQ(o.status, 0) << o.output;
  H5File h((dir / "plane_strain_capsule_kinematic/results.h5").string());
  const auto conv = read_all(h.id(), "/metrics/coupling_converged");
  const auto its = read_all(h.id(), "/metrics/coupling_iterations");
  ASSERT_EQ(conv.size(), 5u);
  for (std::size_t k = 1; k < conv.size(); ++k) {
    EXPECT_EQ(conv[k], 1.0) << k;
    EXPECT_LE(its[k], 6.0) << k;
  }
  // The liquid carries the capsule's holding pressure (20 MPa) with a volume loss of ~p/K.
  const auto v = read_all(h.id(), "/metrics/magnet_volume");
  EXPECT_NEAR(v.back() / v.front(), 1.0, 1e-3);
}

TEST(TwoWayCoupling, TwoWayWithoutTheLiquidBulkResponseIsRefused) {
  const Outcome o = run("validate " + kSmall + " --set run.mode=two-way-implicit");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("needs liquid.cavity_bulk_modulus"), std::string::npos) << o.output;
  const Outcome v = run("validate " + kSmall +
                        " --set run.mode=two-way-implicit --set liquid.cavity_bulk_modulus=1e7MPa");
  EXPECT_EQ(v.status, 0) << v.output;
  EXPECT_NE(v.output.find("coupling: two-way-implicit, pressure mean, aitken"), std::string::npos)
      << v.output;
}

}  // namespace
}  // namespace mushy::e2e

namespace mushy::e2e {
namespace {

// The kinematic backend's axisymmetric mode through the orchestrator: the chapter 4 capsule's
// cavity, FEM alone; the revolved volume of a 10 mm × 10 mm cylinder is held over 50 %.
TEST(KinematicAxisymmetric, CylinderRunsTheFemAloneAndKeepsItsVolume) {
  const auto dir = scratch("kinematic_axisymmetric");
  const Outcome o = run("run " + (kSource / "cases/axisymmetric_capsule_fem.toml").string() +
                        " --set fem.backend=kinematic --set run.output_dir=" + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  const auto run_dir = dir / "axisymmetric_capsule_fem";
  EXPECT_FALSE(std::filesystem::exists(run_dir / "dem_service.log"));
  H5File h((run_dir / "results.h5").string());
  EXPECT_EQ(string_attr(h.id(), "/", "fem_backend"), "kinematic");
  const auto v = read_all(h.id(), "/metrics/magnet_volume");
  ASSERT_EQ(v.size(), 26u);
  const double v0 = 3.14159265358979 * 25e-6 * 10e-3;
  for (double x : v) EXPECT_NEAR(x / v0, 1.0, 1e-12);
}

}  // namespace
}  // namespace mushy::e2e
