// `mushy study` end to end: real `mushy run` processes (each with its own services) through the
// pool. Two workers give the data one gives; a study started again reuses what finished; one
// killed mid-way and started again gives the data of one left alone; a failed run is recorded
// and does not stop the others.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

namespace fs = std::filesystem;
using results::testing::H5File;
using results::testing::read_all;
using results::testing::same_values;
using results::testing::strings;

const std::string kCase = (kSource / "cases/tests/small_capsule.toml").string();
// Two levels of a knob, two seeds: four runs of a few seconds each.
const std::string kVary = " --vary time.safety=0.4,0.2 --seeds 2";

// A folder per test and process (ctest runs a binary's tests in parallel processes).
fs::path folder(const std::string& name) {
  return scratch("study_" + name + "_" + std::to_string(getpid()));
}

// What must agree between two studies of the same runs (the times need not).
std::vector<std::vector<double>> study_values(const fs::path& h5) {
  H5File f(h5.string());
  std::vector<std::vector<double>> v;
  for (const char* p :
       {"runs/seed", "runs/dem_steps", "runs/observables/alignment/curve",
        "runs/observables/alignment/end", "runs/observables/crop_loss/end",
        "runs/observables/mean_interface_pressure/end", "runs/observables/alignment_grid/end",
        "levels/observables/alignment/curve", "levels/observables/alignment/end_error",
        "levels/observables/alignment/end_spread", "levels/reference"})
    v.push_back(read_all(f.id(), p));
  return v;
}

TEST(Study, TwoWorkersGiveTheDataOfOneAndAStudyStartedAgainReusesEveryRun) {
  const fs::path d = folder("workers");
  const auto one = run("study " + kCase + kVary + " --jobs 1 --out " + (d / "one").string());
  ASSERT_EQ(one.status, 0) << one.output;
  const auto two = run("study " + kCase + kVary + " --jobs 2 --out " + (d / "two").string());
  ASSERT_EQ(two.status, 0) << two.output;
  const auto a = study_values(d / "one/study.h5");
  const auto b = study_values(d / "two/study.h5");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], b[i])) << i;
  {
    H5File f((d / "two/study.h5").string());
    for (const auto& s : strings(f.id(), "runs/status")) EXPECT_EQ(s, "completed");
    for (double cpu : read_all(f.id(), "runs/cpu_time")) EXPECT_GT(cpu, 0.0);
    // Smaller safety takes more steps: the cost the study reports is the real one.
    const auto steps = read_all(f.id(), "levels/dem_steps");
    EXPECT_GT(steps[1], 1.5 * steps[0]);
    // The reference (0.2, the more accurate level) has error 0 against itself.
    const auto err = read_all(f.id(), "levels/observables/alignment/end_error");
    EXPECT_EQ(err[1], 0.0);
  }
  EXPECT_TRUE(fs::exists(d / "two/study.txt"));
  EXPECT_GT(fs::file_size(d / "two/study_error.png"), 1000u);
  EXPECT_GT(fs::file_size(d / "two/study_alignment.png"), 1000u);
  EXPECT_NE(two.output.find("time.safety: reference level 0.2"), std::string::npos) << two.output;

  const auto again = run("study " + kCase + kVary + " --out " + (d / "two").string());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("4 of 4 runs finished before: reused"), std::string::npos)
      << again.output;
  EXPECT_EQ(again.output.find("started "), std::string::npos) << again.output;
  const auto c = study_values(d / "two/study.h5");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], c[i])) << i;

  // Another --set over the same folder would mix incomparable runs: refused, nothing lost.
  const auto other =
      run("study " + kCase + kVary + " --set grains.count=30 --out " + (d / "two").string());
  EXPECT_EQ(other.status, 2) << other.output;
  EXPECT_NE(other.output.find("another case or other --set"), std::string::npos) << other.output;
  EXPECT_TRUE(same_values(a[2], study_values(d / "two/study.h5")[2]));
  fs::remove_all(d);
}

TEST(Study, KilledMidwayAndStartedAgainGivesTheDataOfAStudyLeftAlone) {
  const fs::path d = folder("killed");
  const auto alone = run("study " + kCase + kVary + " --jobs 1 --out " + (d / "alone").string());
  ASSERT_EQ(alone.status, 0) << alone.output;

  const fs::path out = d / "killed";
  const int pid =
      start_in_background("study " + kCase + kVary + " --jobs 1 --out " + out.string(), d / "log");
  ASSERT_GT(pid, 0);
  // Kill it once the first run has finished and the second is under way.
  const fs::path first = out / "runs/time.safety_0.4_seed1/pool.record";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(first) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(first));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_FALSE(fs::exists(out / "study.h5"));
  EXPECT_FALSE(fs::exists(out / "runs/time.safety_0.4_seed2/pool.record"))
      << "the second run finished before the kill: lengthen the runs";

  const auto restarted = run("study " + kCase + kVary + " --jobs 1 --out " + out.string());
  ASSERT_EQ(restarted.status, 0) << restarted.output;
  EXPECT_NE(restarted.output.find("1 of 4 runs finished before: reused"), std::string::npos)
      << restarted.output;
  const auto a = study_values(d / "alone/study.h5");
  const auto b = study_values(out / "study.h5");
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same_values(a[i], b[i])) << i;
  fs::remove_all(d);
}

TEST(Study, AFailedRunIsRecordedWithItsErrorAndTheOthersGoOn) {
  const fs::path d = folder("failed");
  // An inertial bound no run can keep, as an error: that level's runs stop at increment 1.
  const std::string args = "study " + kCase +
                           " --vary time.max_inertial_number=1e-12,1 --seeds 1 --set "
                           "time.on_inertial_excess=error --out " +
                           d.string();
  const auto o = run(args);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("1 of 2 runs did not complete"), std::string::npos) << o.output;
  H5File f((d / "study.h5").string());
  const auto status = strings(f.id(), "runs/status");
  ASSERT_EQ(status.size(), 2u);
  EXPECT_EQ(status[0].rfind("failed: ", 0), 0u) << status[0];
  EXPECT_NE(status[0].find("inertial"), std::string::npos) << status[0];
  EXPECT_EQ(status[1], "completed");
  std::ifstream txt(d / "study.txt");
  const std::string text((std::istreambuf_iterator<char>(txt)), {});
  EXPECT_NE(text.find("did not complete"), std::string::npos) << text;
  // A failed run finished: started again, the study does not run it twice.
  const auto again = run(args);
  EXPECT_NE(again.output.find("2 of 2 runs finished before: reused"), std::string::npos)
      << again.output;
  fs::remove_all(d);
}

}  // namespace
}  // namespace mushy::e2e
