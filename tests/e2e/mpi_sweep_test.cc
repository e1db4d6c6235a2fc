// `mushy sweep` under `mpirun -n 2` (issue 16, docs/cluster.md): rank 0 hands the runs to the
// ranks as they free up. The same small grid gives, through the ranks, the sweep.h5 the pool
// gives alone (every dataset and attribute but the times); a run that fails on the worker rank
// is recorded as failed; a command that fails on rank 0 ends every rank at once.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

namespace fs = std::filesystem;
using results::testing::H5File;
using results::testing::read_all;
using results::testing::strings;

// A folder per test and process (ctest runs a binary's tests in parallel processes).
fs::path folder(const std::string& name) {
  return scratch("mpi_sweep_" + name + "_" + std::to_string(getpid()));
}

// `mpirun -n RANKS mushy ARGS`. As root Open MPI needs its two consent variables; a container
// may forbid the shared-memory single copy (ptrace), which these few small messages do not need.
// Under the sanitizers, leak checking is off in the ranks (and so in their runs): Open MPI keeps
// allocations until exit in components it has unloaded by then, which no suppression can name.
// The runs' own leaks are checked by the pool's tests (study_e2e_test); ASan's and UBSan's
// other checks stay on here.
Outcome mpirun(int ranks, const std::string& args) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string env =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "OMPI_MCA_btl_vader_single_copy_mechanism=none ASAN_OPTIONS='" +
      std::string(asan ? asan : "") + ":detect_leaks=0' timeout 120 " + MUSHY_MPIEXEC +
      " --oversubscribe -n " + std::to_string(ranks) + " " + (kBin / "mushy").string() + " " +
      args + " 2>&1";
  return run_shell(env);
}

// The grid of Sweep.AGridGives... (tests/e2e/sweep_test.cc): four runs of about a second.
fs::path grid_file(const fs::path& dir) {
  const fs::path p = dir / "sweep.toml";
  std::ofstream(p) << "case = \"" << (kSource / "cases/tests/small_capsule.toml").string()
                   << "\"\nseeds = 1\nstrategy = \"grid\"\n[set]\n\"stroke.increments\" = 2\n"
                      "[[factors]]\nkey = \"grains.aspect_ratio\"\nlevels = [1.5, 2.5]\n"
                      "[[factors]]\nkey = \"grains.solid_fraction\"\nlevels = [\"65 %\", \"70 "
                      "%\"]\n";
  return p;
}

// h5diff's verdict on two sweep.h5: every dataset and attribute but the runs' times.
int h5diff_but_times(const fs::path& a, const fs::path& b) {
  const std::string cmd = "h5diff --exclude-path /runs/cpu_time --exclude-path /runs/wall_time " +
                          a.string() + " " + b.string() + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(MpiSweep, TwoRanksGiveTheSweepDataOfThePool) {
  const fs::path d = folder("grid");
  const fs::path file = grid_file(d);
  const auto pool = run("sweep " + file.string() + " --jobs 2 --out " + (d / "pool").string());
  ASSERT_EQ(pool.status, 0) << pool.output;
  const auto ranks =
      mpirun(2, "sweep " + file.string() + " --jobs 1 --out " + (d / "mpi").string());
  ASSERT_EQ(ranks.status, 0) << ranks.output;
  // Both ranks ran some: the first run on rank 0, the second on rank 1.
  EXPECT_NE(ranks.output.find("seed 1 on rank 0"), std::string::npos) << ranks.output;
  EXPECT_NE(ranks.output.find("seed 1 on rank 1"), std::string::npos) << ranks.output;
  // One sweep.h5, written by rank 0 only: one summary printed.
  EXPECT_EQ(ranks.output.find("wrote "), ranks.output.rfind("wrote ")) << ranks.output;
  EXPECT_EQ(h5diff_but_times(d / "pool/sweep.h5", d / "mpi/sweep.h5"), 0);
  {
    H5File f((d / "mpi/sweep.h5").string());
    EXPECT_EQ(read_all(f.id(), "conditions/crop_loss").size(), 4u);
    for (const auto& s : strings(f.id(), "runs/status")) EXPECT_EQ(s, "completed");
    // The times came back from the rank that ran each.
    for (double cpu : read_all(f.id(), "runs/cpu_time")) EXPECT_GT(cpu, 0.0);
    for (double wall : read_all(f.id(), "runs/wall_time")) EXPECT_GT(wall, 0.0);
  }
  fs::remove_all(d);
}

TEST(MpiSweep, ARunThatFailsOnTheWorkerRankIsRecordedAsFailed) {
  const fs::path d = folder("failed");
  // An inertial bound no run can keep, as an error: that level's run stops at increment 1. It
  // is the second run, handed to rank 1.
  const fs::path file = d / "sweep.toml";
  std::ofstream(file) << "case = \"" << (kSource / "cases/tests/small_capsule.toml").string()
                      << "\"\nseeds = 1\nstrategy = \"grid\"\n[set]\n\"stroke.increments\" = "
                         "2\n\"time.on_inertial_excess\" = \"error\"\n"
                         "[[factors]]\nkey = \"time.max_inertial_number\"\nlevels = [1, 1e-12]\n";
  const auto o = mpirun(2, "sweep " + file.string() + " --jobs 1 --out " + (d / "out").string());
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("time.max_inertial_number=1e-12, seed 1 on rank 1"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("1 of 2 runs did not complete"), std::string::npos) << o.output;
  H5File f((d / "out/sweep.h5").string());
  const auto status = strings(f.id(), "runs/status");
  ASSERT_EQ(status.size(), 2u);
  EXPECT_EQ(status[0], "completed");
  EXPECT_EQ(status[1].rfind("failed: ", 0), 0u) << status[1];
  EXPECT_TRUE(fs::exists(d / "out/runs/time.max_inertial_number_1e-12_seed1/pool.record"));
  fs::remove_all(d);
}

TEST(MpiSweep, ACommandThatFailsOnRankZeroEndsEveryRank) {
  const fs::path d = folder("bad");
  const auto o =
      mpirun(2, "sweep " + (d / "missing.toml").string() + " --out " + (d / "out").string());
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("missing.toml"), std::string::npos) << o.output;
  EXPECT_LT(o.seconds, 60.0) << "a worker rank waited on";
  fs::remove_all(d);
}

}  // namespace
}  // namespace mushy::e2e
