// `mushy sweep` end to end: real runs through the pool. A grid sweep gives the same sweep.h5
// with one worker and with two, a sweep started again reuses every run, and the one-factor
// strategy runs each next factor at the level it chose for the earlier one.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace mushy::e2e
