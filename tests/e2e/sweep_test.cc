// `mushy sweep` end to end: real runs through the pool. A grid sweep gives the same sweep.h5
// with one worker and with two, a sweep started again reuses every run, the one-factor strategy
// runs each next factor at the level it chose for the earlier one, a sweep killed mid-way and
// started again gives the data of one left alone, and optimise reports the optimum of its fit.
// The runs of two workers share the cores (MUSHY_RUN_CORES): each DEM takes half.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

namespace fs = std::filesystem;
using results::testing::H5File;
using results::testing::number_attr;
using results::testing::read_all;
using results::testing::same_values;
using results::testing::strings;

double bound_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  return sched_getaffinity(0, sizeof set, &set) == 0 ? CPU_COUNT(&set) : 1;
}

// A folder per test and process (ctest runs a binary's tests in parallel processes).
fs::path folder(const std::string& name) {
  return scratch("sweep_" + name + "_" + std::to_string(getpid()));
}

fs::path sweep_file(const fs::path& dir, const std::string& strategy) {
  const fs::path p = dir / "sweep.toml";
  std::ofstream(p) << "case = \"" << (kSource / "cases/tests/small_capsule.toml").string()
                   << "\"\nseeds = 1\nstrategy = \"" << strategy
                   << "\"\n[set]\n\"stroke.increments\" = 2\n"
                      "[[factors]]\nkey = \"grains.aspect_ratio\"\nlevels = [1.5, 2.5]\n"
                      "[[factors]]\nkey = \"grains.solid_fraction\"\nlevels = [\"65 %\", \"70 "
                      "%\"]\n";
  return p;
}

std::vector<std::vector<double>> sweep_values(const fs::path& h5) {
  H5File f(h5.string());
  std::vector<std::vector<double>> v;
  for (const char* p : {"conditions/crop_loss", "conditions/cropped_alignment",
                        "conditions/alignment", "conditions/pareto", "runs/condition", "runs/seed",
                        "runs/alignment", "runs/cropped_alignment"})
    v.push_back(read_all(f.id(), p));
  return v;
}

TEST(Sweep, AGridGivesTheSameDataWithOneWorkerAndTwoAndAStartAgainReusesItsRuns) {
  const fs::path d = folder("grid");
  const fs::path file = sweep_file(d, "grid");
  const auto one = run("sweep " + file.string() + " --jobs 1 --out " + (d / "one").string());
  ASSERT_EQ(one.status, 0) << one.output;
  const auto two = run("sweep " + file.string() + " --jobs 2 --out " + (d / "two").string());
  ASSERT_EQ(two.status, 0) << two.output;
  const auto a = sweep_values(d / "one/sweep.h5");
  const auto b = sweep_values(d / "two/sweep.h5");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], b[i])) << i;
  {
    H5File f((d / "two/sweep.h5").string());
    EXPECT_EQ(read_all(f.id(), "conditions/crop_loss").size(), 4u);  // 2 x 2
    for (const auto& s : strings(f.id(), "runs/status")) EXPECT_EQ(s, "completed");
    const auto levels = strings(f.id(), "conditions/level_0");
    EXPECT_EQ(levels, (std::vector<std::string>{"1.5", "1.5", "2.5", "2.5"}));
    // The chosen condition is on the Pareto front.
    const auto best = static_cast<std::size_t>(number_attr(f.id(), "/", "best"));
    EXPECT_EQ(read_all(f.id(), "conditions/pareto").at(best), 1.0);
  }
  EXPECT_GT(fs::file_size(d / "two/sweep_factors.png"), 1000u);
  EXPECT_GT(fs::file_size(d / "two/sweep_pareto.png"), 1000u);
  // run.threads = 0: one worker's runs take every core, two workers' runs half each.
  const double cores = bound_cores();
  for (const auto& [out, share] :
       {std::pair{"one", cores}, std::pair{"two", std::max(1.0, std::floor(cores / 2))}}) {
    int seen = 0;
    for (const auto& run_dir : fs::directory_iterator(d / out / "runs")) {
      H5File f((run_dir.path() / "results.h5").string());
      EXPECT_EQ(number_attr(f.id(), "/setup", "dem_threads"), share) << run_dir.path();
      ++seen;
    }
    EXPECT_EQ(seen, 4) << out;
  }
  const auto again = run("sweep " + file.string() + " --out " + (d / "two").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("4 of 4 runs finished before: reused"), std::string::npos)
      << again.output;
  const auto c = sweep_values(d / "two/sweep.h5");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], c[i])) << i;
  fs::remove_all(d);
}

TEST(Sweep, OneFactorRunsEachNextFactorAtTheLevelChosenForTheEarlier) {
  const fs::path d = folder("onefactor");
  const fs::path file = sweep_file(d, "one-factor");
  const auto o = run("sweep " + file.string() + " --out " + (d / "out").string());
  ASSERT_EQ(o.status, 0) << o.output;
  H5File f((d / "out/sweep.h5").string());
  const auto stage = read_all(f.id(), "conditions/stage");
  ASSERT_EQ(stage.size(), 4u);  // 2 levels of the first factor, then 2 of the second
  const auto ac = read_all(f.id(), "conditions/cropped_alignment");
  const auto c = read_all(f.id(), "conditions/crop_loss");
  const auto first = strings(f.id(), "conditions/level_0");
  // Stage 1's choice: the less crop loss, equal loss the better aligned.
  const std::size_t pick = (c[0] < c[1] || (c[0] == c[1] && ac[0] >= ac[1])) ? 0 : 1;
  EXPECT_EQ(first[2], first[pick]);
  EXPECT_EQ(first[3], first[pick]);
  EXPECT_NE(o.output.find("stage 1: grains.aspect_ratio = " + first[pick] + " chosen"),
            std::string::npos)
      << o.output;
  // The second stage's level at the case's own solid fraction (70 %) is stage 1's chosen run:
  // the same case, run once.
  std::size_t runs = 0;
  for (const auto& e : fs::directory_iterator(d / "out/runs")) runs += e.is_directory();
  EXPECT_EQ(runs, 3u);
  fs::remove_all(d);
}

// Killed in its second stage and started again, a one-factor sweep plans the same stages from
// the runs it kept and gives the data of a sweep left alone.
TEST(Sweep, KilledInItsSecondStageAndStartedAgainGivesTheDataOfASweepLeftAlone) {
  const fs::path d = folder("killed");
  const fs::path file = sweep_file(d, "one-factor");
  const auto alone = run("sweep " + file.string() + " --jobs 1 --out " + (d / "alone").string());
  ASSERT_EQ(alone.status, 0) << alone.output;

  const fs::path out = d / "killed";
  const int pid =
      start_in_background("sweep " + file.string() + " --jobs 1 --out " + out.string(), d / "log");
  ASSERT_GT(pid, 0);
  // Stage 2's one new run (its other level is stage 1's choice): kill the sweep once it started.
  const auto stage2 = [&]() -> std::optional<fs::path> {
    if (!fs::exists(out / "runs")) return std::nullopt;
    for (const auto& e : fs::directory_iterator(out / "runs"))
      if (e.path().filename().string().find("solid_fraction_65pct") != std::string::npos)
        return e.path();
    return std::nullopt;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!stage2() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(stage2());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(fs::exists(out / "sweep.h5"));
  EXPECT_FALSE(fs::exists(*stage2() / "pool.record"))
      << "stage 2's run finished before the kill: lengthen the runs";

  const auto restarted = run("sweep " + file.string() + " --jobs 1 --out " + out.string());
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  EXPECT_NE(restarted.output.find("2 of 2 runs finished before: reused"), std::string::npos)
      << restarted.output;
  const auto a = sweep_values(d / "alone/sweep.h5");
  const auto b = sweep_values(out / "sweep.h5");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], b[i])) << i;
  {
    H5File f((out / "sweep.h5").string());
    for (const auto& s : strings(f.id(), "runs/status")) EXPECT_EQ(s, "completed");
  }
  fs::remove_all(d);
}

// The deal.II capsule, so that C varies with the die angle; a short stroke.
TEST(Sweep, OptimiseFitsTheConditionsItRanAndReportsTheOptimumOfThatFit) {
  const fs::path d = folder("optimise");
  const fs::path file = d / "sweep.toml";
  std::ofstream(file) << "case = \"" << (kSource / "cases/plane_strain_capsule.toml").string()
                      << "\"\nseeds = 1\nstrategy = \"optimise\"\n[optimise]\nbudget = 6\n"
                         "[set]\n\"grains.count\" = 40\n\"stroke.final_reduction\" = \"8 %\"\n"
                         "\"stroke.increments\" = 2\n\"output.frames_at\" = [\"8 %\"]\n"
                         "[[factors]]\nkey = \"fem.die_angle\"\nrange = [-2, 5]\nunit = \"deg\"\n";
  const auto r = run("sweep " + file.string() + " --jobs 2 --out " + (d / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  H5File f((d / "out/sweep.h5").string());
  // The design's five levels, then the confirmation at the optimum of their fit (a design point
  // again is not rerun).
  const auto levels = strings(f.id(), "conditions/level_0");
  ASSERT_GE(levels.size(), 5u);
  ASSERT_LE(levels.size(), 6u);
  EXPECT_EQ(std::vector<std::string>(levels.begin(), levels.begin() + 5),
            (std::vector<std::string>{"-2 deg", "-0.25 deg", "1.5 deg", "3.25 deg", "5 deg"}));
  const auto confirmation = number_attr(f.id(), "optimum", "confirmation");
  ASSERT_LT(confirmation, static_cast<double>(levels.size()));
  EXPECT_EQ(number_attr(f.id(), "optimum", "points"), static_cast<double>(levels.size()));
  // An independent fit of the conditions' (theta_d, C): the optimum is its parabola's least point
  // in the range (to the candidates' step, 0.035 deg here).
  const auto c = read_all(f.id(), "conditions/crop_loss");
  double m[3][4] = {};
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double x = std::stod(levels[i]), row[3] = {1, x, x * x};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) m[a][b] += row[a] * row[b];
      m[a][3] += row[a] * c[i];
    }
  }
  for (int a = 0; a < 3; ++a)  // Gauss–Jordan on the normal equations
    for (int b = 0; b < 3; ++b)
      if (b != a) {
        const double k = m[b][a] / m[a][a];
        for (int j = 0; j < 4; ++j) m[b][j] -= k * m[a][j];
      }
  const auto fit = [&](double x) {
    return m[0][3] / m[0][0] + m[1][3] / m[1][1] * x + m[2][3] / m[2][2] * x * x;
  };
  double best = -2;
  for (double x = -2; x <= 5 + 1e-9; x += 1e-3)
    if (fit(x) < fit(best)) best = x;
  const auto value = read_all(f.id(), "optimum/values");
  ASSERT_EQ(value.size(), 1u);
  EXPECT_NEAR(value[0], best, 0.036);
  EXPECT_NEAR(number_attr(f.id(), "optimum", "crop_loss"), fit(value[0]), 1e-9);
  std::ifstream text(d / "out/sweep.txt");
  const std::string t((std::istreambuf_iterator<char>(text)), {});
  EXPECT_NE(t.find("optimum of the response surfaces (" + std::to_string(levels.size()) +
                   " conditions, " + std::to_string(levels.size()) + " runs): fem.die_angle = "),
            std::string::npos)
      << t;
  fs::remove_all(d);
}

}  // namespace
}  // namespace mushy::e2e
