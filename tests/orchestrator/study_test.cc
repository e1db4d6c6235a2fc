// The numbers of `mushy study`: Richardson extrapolation, the levels' order, means, seed
// spreads and errors, the sampling of a curve, and the --vary and plan checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "orchestrator/batch/study_analysis.h"
#include "orchestrator/batch/study_plan.h"
#include "orchestrator/results/run_observables.h"
#include "support/case.h"

namespace mushy::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Richardson, RecoversLimitAndOrderOfAPowerLaw) {
  // f(h) = 0.9 + 0.2 h^1.5 at h = 0.05, 0.1, 0.2: the limit 0.9 and the order 1.5.
  auto f = [](double h) { return 0.9 + 0.2 * std::pow(h, 1.5); };
  const auto ex = richardson(f(0.05), f(0.1), f(0.2), 2.0);
  ASSERT_TRUE(ex);
  EXPECT_NEAR(ex->order, 1.5, 1e-12);
  EXPECT_NEAR(ex->value, 0.9, 1e-12);
}

TEST(Richardson, RefusesNonMonotoneOrDivergingLevels) {
  EXPECT_FALSE(richardson(1.0, 1.1, 1.05, 2.0));  // oscillating
  EXPECT_FALSE(richardson(1.0, 1.2, 1.3, 2.0));   // differences growing towards accuracy
  EXPECT_FALSE(richardson(1.0, 1.0, 1.1, 2.0));   // no difference at the accurate end
  EXPECT_FALSE(richardson(1.0, 1.1, 1.3, 1.0));   // no ratio
}

TEST(GeometricRatio, NeedsThreeLevelsInProgressionOrientedToAccuracy) {
  EXPECT_DOUBLE_EQ(*geometric_ratio({1e8, 1e7, 1e6}, true), 10.0);
  EXPECT_DOUBLE_EQ(*geometric_ratio({50, 100, 200}, false), 2.0);
  EXPECT_FALSE(geometric_ratio({1e8, 1e7, 3e6}, true));
  EXPECT_FALSE(geometric_ratio({1e7, 1e6}, true));
  EXPECT_FALSE(geometric_ratio({1e6, 1e7, 1e8}, true));  // least accurate last: not a ratio > 1
}

TEST(SampleCurve, InterpolatesInsideAndIsNaNBeyond) {
  const std::vector<double> x{0, 0.1, 0.2}, y{1, 3, 2};
  const auto s = results::sample_curve(x, y, {0, 0.05, 0.1, 0.15, 0.2, 0.25});
  EXPECT_DOUBLE_EQ(s[0], 1);
  EXPECT_DOUBLE_EQ(s[1], 2);
  EXPECT_DOUBLE_EQ(s[2], 3);
  EXPECT_DOUBLE_EQ(s[3], 2.5);
  EXPECT_DOUBLE_EQ(s[4], 2);
  EXPECT_TRUE(std::isnan(s[5]));
}

TEST(ParseVary, ReadsLevelsAndRefusesMalformedOnes) {
  const Vary v = parse_vary("time.safety = 0.3, 0.1,0.03");
  EXPECT_EQ(v.key, "time.safety");
  EXPECT_EQ(v.levels, (std::vector<std::string>{"0.3", "0.1", "0.03"}));
  EXPECT_THROW(parse_vary("time.safety"), std::invalid_argument);
  EXPECT_THROW(parse_vary("time.safety=0.3,,0.1"), std::invalid_argument);
  EXPECT_THROW(parse_vary("time.safety=0.3,0.3"), std::invalid_argument);
}

const std::string kCase = std::string(MUSHY_SOURCE_DIR) + "/cases/tests/small_capsule.toml";

TEST(StudyPlan, OrdersLevelsLeastToMostAccurateAndNamesAFolderPerRun) {
  StudyOptions o;
  o.case_file = kCase;
  o.vary = {parse_vary("time.safety=0.1,0.4,0.2"), parse_vary("grains.count=60,30")};
  o.seeds = 2;
  o.out = "study_out";
  const StudyPlan p = make_study_plan(o);
  ASSERT_EQ(p.data.levels.size(), 5u);
  ASSERT_EQ(p.jobs.size(), 10u);
  // Smaller safety is more accurate: 0.4, 0.2, 0.1; more grains are: 30, 60.
  const auto& k0 = p.data.knobs[0].levels;
  EXPECT_EQ(p.data.levels[k0[0]].level, "0.4");
  EXPECT_EQ(p.data.levels[k0[2]].level, "0.1");
  const auto& k1 = p.data.knobs[1].levels;
  EXPECT_EQ(p.data.levels[k1[1]].level, "60");
  EXPECT_EQ(p.jobs[0].folder, std::filesystem::path("study_out/runs/time.safety_0.1_seed1"));
  EXPECT_EQ(p.jobs[0].sets.back(), "run.seed=1");
  EXPECT_EQ(p.data.reductions.size(), 5u);  // 0 to 20 % every 5 %
}

TEST(StudyPlan, LevelsThatLeaveTheCaseAsItIsShareTheirRuns) {
  // small_capsule.toml sets time.safety = 0.3 and grains.count = 40: those two levels are one
  // setting, run once per seed.
  StudyOptions o;
  o.case_file = kCase;
  o.vary = {parse_vary("time.safety=0.3,0.1"), parse_vary("grains.count=40,60")};
  o.seeds = 2;
  const StudyPlan p = make_study_plan(o);
  EXPECT_EQ(p.data.runs.size(), 8u);
  EXPECT_EQ(p.jobs.size(), 6u);
  ASSERT_EQ(p.run_job.size(), 8u);
  EXPECT_EQ(p.run_job[4], p.run_job[0]);  // grains.count=40 seed 1 is time.safety=0.3 seed 1
  EXPECT_EQ(p.run_job[5], p.run_job[1]);
  EXPECT_EQ(p.data.runs[4].folder, p.data.runs[0].folder);
  EXPECT_NE(p.run_job[6], p.run_job[0]);
}

TEST(StudyPlan, RefusesBadKeysAndLevelsBeforeAnythingRuns) {
  StudyOptions o;
  o.case_file = kCase;
  o.vary = {parse_vary("time.safty=0.1")};
  try {
    make_study_plan(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean time.safety"), std::string::npos);
  }
  o.vary = {parse_vary("time.safety=0.1,7")};
  try {
    make_study_plan(o);
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("time.safety = 7"), std::string::npos) << e.what();
  }
  o.vary = {parse_vary("run.seed=1,2")};
  EXPECT_THROW(make_study_plan(o), std::invalid_argument);
}

// A run's observables with a final A and an A-curve a + b r.
results::RunObservables synthetic(double a_end, double pressure) {
  results::RunObservables r;
  r.status = "completed";
  r.dem_steps = 100;
  r.observables.push_back({"alignment", "", {a_end - 0.1, a_end}, {a_end}});
  r.observables.push_back({"mean_interface_pressure", "Pa", {kNaN, pressure}, {pressure}});
  return r;
}

TEST(AnalyseStudy, MeansSpreadsErrorsAndARichardsonReference) {
  // Mass-scaling levels 1e3, 1e2, 1e1 with final A = 0.9 + 0.01 m^(1/2)-like power law:
  // A(m) = 0.9 + c m^p, p = log10 of the ratio of differences.
  results::StudyData d;
  d.reductions = {0, 0.05};
  const std::vector<double> m{1e3, 1e2, 1e1};
  auto A = [](double mass) { return 0.9 + 0.001 * std::sqrt(mass); };
  for (std::size_t i = 0; i < m.size(); ++i)
    d.levels.push_back({"time.mass_scaling", std::to_string(m[i]), m[i], false, 2, 0, 0, 0, 0, {}});
  d.knobs.push_back({"time.mass_scaling", "", kNaN, {0, 1, 2}, {}});
  std::vector<std::optional<results::RunObservables>> obs;
  for (std::size_t i = 0; i < m.size(); ++i)
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      results::StudyRun run;
      run.knob = "time.mass_scaling";
      run.level_index = i;
      run.seed = seed;
      run.status = "completed";
      run.cpu_time = 10.0 * static_cast<double>(i + 1) * static_cast<double>(seed);
      d.runs.push_back(run);
      // Seeds 1 and 2 differ by ±1e-5 in A: a spread far below the level differences.
      obs.push_back(synthetic(A(m[i]) + (seed == 1 ? -1e-5 : 1e-5), 1e5 * (i + 1)));
    }
  analyse_study(d, obs);
  const auto& k = d.knobs[0];
  EXPECT_NEAR(k.observed_order, 0.5, 1e-9);
  EXPECT_NE(k.reference.find("Richardson"), std::string::npos) << k.reference;
  ASSERT_FALSE(k.reference_values.empty());
  EXPECT_NEAR(k.reference_values[0].end_mean[0], 0.9, 1e-9);
  const auto& coarse = d.levels[0];
  EXPECT_EQ(coarse.completed, 2u);
  EXPECT_DOUBLE_EQ(coarse.cpu_time, 15.0);
  EXPECT_NEAR(coarse.observables[0].end_spread, std::sqrt(2.0) * 1e-5, 1e-12);
  EXPECT_NEAR(coarse.observables[0].end_error, A(1e3) - 0.9, 1e-9);
  EXPECT_NEAR(coarse.observables[0].curve_error, A(1e3) - 0.9, 1e-9);
  for (const auto& l : d.levels) EXPECT_FALSE(l.reference);  // the extrapolation is
}

TEST(AnalyseStudy, FallsBackToTheMostAccurateLevelWhenDifferencesAreNoise) {
  results::StudyData d;
  d.reductions = {0, 0.05};
  for (double v : {0.4, 0.2, 0.1})
    d.levels.push_back({"time.safety", std::to_string(v), v, false, 2, 0, 0, 0, 0, {}});
  d.knobs.push_back({"time.safety", "", kNaN, {0, 1, 2}, {}});
  std::vector<std::optional<results::RunObservables>> obs;
  const double a[] = {0.80, 0.79, 0.7895};
  for (std::size_t i = 0; i < 3; ++i)
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      results::StudyRun run;
      run.knob = "time.safety";
      run.level_index = i;
      run.seed = seed;
      run.status = i == 1 && seed == 2 ? "failed: x" : "completed";
      d.runs.push_back(run);
      obs.push_back(synthetic(a[i] + (seed == 1 ? -0.05 : 0.05), 1e5));
    }
  obs[3].reset();  // the failed run left nothing readable
  analyse_study(d, obs);
  EXPECT_TRUE(d.levels[2].reference);
  EXPECT_NE(d.knobs[0].reference.find("not applicable"), std::string::npos);
  EXPECT_EQ(d.levels[1].completed, 1u);
  EXPECT_TRUE(std::isnan(d.levels[1].observables[0].end_spread));  // one seed: no spread
  EXPECT_DOUBLE_EQ(d.levels[2].observables[0].end_error, 0.0);
  EXPECT_NEAR(d.levels[0].observables[0].end_error, 0.0105, 1e-12);
}

}  // namespace
}  // namespace mushy::batch
