// End to end: the orchestrator starts the real services, which speak the real contract;
// failures of either service end the run cleanly with the finished increments on disk.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::read_all;
using results::testing::string_attr;

const std::string kSmall = (kSource / "cases/tests/small_capsule.toml").string();

std::string out_flag(const std::filesystem::path& dir) {
  return " --set run.output_dir=" + dir.string();
}

TEST(EndToEnd, SmallCaseRunsThroughBothServices) {
  const auto dir = scratch("small");
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set output.progress=true");
  ASSERT_EQ(o.status, 0) << o.output;
  const auto run_dir = dir / "small_capsule";
  for (const char* f : {"results.h5", "results.xdmf", "summary.txt", "alignment.png",
                        "snapshot_000.png", "snapshot_010.png", "snapshot_020.png"})
    EXPECT_TRUE(std::filesystem::exists(run_dir / f)) << f;
  H5File h5((run_dir / "results.h5").string());
  EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
  const auto a = read_all(h5.id(), "/metrics/alignment");
  const auto r = read_all(h5.id(), "/metrics/reduction");
  ASSERT_EQ(a.size(), 5u);  // the packed state and 4 increments
  EXPECT_NEAR(r.back(), 0.20, 1e-12);
  for (double v : a) EXPECT_TRUE(v > 0.0 && v <= 1.0) << v;
  // Upsetting rotates the major axes away from the stroke: A grows [spec 4].
  EXPECT_GT(a.back(), a.front());
  // The interface the DEM followed is the FEM's: the cavity keeps its area (constant volume).
  const auto v = read_all(h5.id(), "/metrics/magnet_volume");
  for (double x : v) EXPECT_NEAR(x / v.front(), 1.0, 1e-12);
  // The kinematic backend upsets the magnet itself: its own reduction is the stroke's.
  const auto m = read_all(h5.id(), "/metrics/magnet_reduction");
  ASSERT_EQ(m.size(), r.size());
  for (std::size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(m[i], r[i], 1e-12) << "row " << i;
}

// Every shipped case is run by a test: the default one shortened (fewer grains, 4 % stroke).
TEST(EndToEnd, DefaultCaseRunsShortened) {
  const auto dir = scratch("default");
  const Outcome o =
      run("run " + (kSource / "cases/plane_strain_capsule.toml").string() + out_flag(dir) +
          " --set grains.count=60 --set stroke.final_reduction=4% "
          "--set stroke.increments=2 --set output.frames_at=[0%,4%]");
  ASSERT_EQ(o.status, 0) << o.output;
  H5File h5((dir / "plane_strain_capsule/results.h5").string());
  EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
  EXPECT_EQ(read_all(h5.id(), "/metrics/alignment").size(), 3u);
  EXPECT_TRUE(std::filesystem::exists(dir / "plane_strain_capsule/snapshot_004.png"));
}

// A billet between flat dies with liquid cells (thesis ch. 5): no FEM is started, the dies
// move, and the cells' pressure field is recorded.
TEST(EndToEnd, BilletWithLiquidCellsRunsTheDemAlone) {
  const auto dir = scratch("billet");
  const Outcome o = run("run " + (kSource / "cases/billet_discs_2d.toml").string() + out_flag(dir) +
                        " --set grains.count=80 --set stroke.final_reduction=2% "
                        "--set stroke.increments=2 --set output.frames_at=[0%,2%]");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("no FEM"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("fem_service ("), std::string::npos) << "an FEM was started";
  const auto run_dir = dir / "billet_discs_2d";
  EXPECT_FALSE(std::filesystem::exists(run_dir / "fem_service.log"));
  H5File h5((run_dir / "results.h5").string());
  EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
  const auto upper = read_all(h5.id(), "/metrics/upper_die");
  ASSERT_EQ(upper.size(), 3u);
  EXPECT_NEAR(upper.back() / 5e-3, 0.98, 1e-12);  // the die moved by 2 %
  const auto cells = read_all(h5.id(), "/metrics/liquid_active_cells");
  EXPECT_GT(cells.back(), 50.0);  // about two triangles per grain inside the billet
  EXPECT_TRUE(std::filesystem::exists(run_dir / "snapshot_002.png"));
}

TEST(EndToEnd, SameSeedSameResult) {
  const auto d1 = scratch("seed1"), d2 = scratch("seed2");
  ASSERT_EQ(run("run " + kSmall + out_flag(d1)).status, 0);
  ASSERT_EQ(run("run " + kSmall + out_flag(d2)).status, 0);
  H5File a((d1 / "small_capsule/results.h5").string());
  H5File b((d2 / "small_capsule/results.h5").string());
  EXPECT_EQ(read_all(a.id(), "/metrics/alignment"), read_all(b.id(), "/metrics/alignment"));
  EXPECT_EQ(read_all(a.id(), "/frames/frame_0002/position"),
            read_all(b.id(), "/frames/frame_0002/position"));
  const auto d3 = scratch("seed3");
  ASSERT_EQ(run("run " + kSmall + out_flag(d3) + " --set run.seed=4").status, 0);
  H5File c((d3 / "small_capsule/results.h5").string());
  EXPECT_NE(read_all(a.id(), "/frames/frame_0000/position"),
            read_all(c.id(), "/frames/frame_0000/position"));
}

// Replay: the DEM follows the interfaces an earlier one-way run recorded, no FEM is started,
// and the DEM's results are bit for bit those of the live run.
TEST(EndToEnd, ReplayGivesTheLiveOneWayResult) {
  const auto live = scratch("replay_live"), again = scratch("replay_again");
  ASSERT_EQ(run("run " + kSmall + out_flag(live)).status, 0);
  const auto recorded = live / "small_capsule/results.h5";
  const Outcome o = run("run " + kSmall + out_flag(again) +
                        " --set run.mode=replay --set run.replay_from=" + recorded.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_FALSE(std::filesystem::exists(again / "small_capsule/fem_service.log"));
  H5File a(recorded.string());
  H5File b((again / "small_capsule/results.h5").string());
  EXPECT_EQ(string_attr(b.id(), "/", "fem_backend"), "replay");
  // Bit for bit, NaN (row 0 of the DEM's series) matching NaN.
  for (const char* series : {"/metrics/alignment", "/metrics/mean_interface_pressure",
                             "/metrics/kinetic_energy", "/interface/coords"})
    EXPECT_TRUE(results::testing::same_values(read_all(a.id(), series), read_all(b.id(), series)))
        << series;
  EXPECT_EQ(read_all(a.id(), "/frames/frame_0002/position"),
            read_all(b.id(), "/frames/frame_0002/position"));
  // A recording with another increment count is refused, naming both keys.
  const Outcome bad =
      run("run " + kSmall + out_flag(scratch("replay_bad")) +
          " --set run.mode=replay --set stroke.increments=7 --set run.replay_from=" +
          recorded.string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("stroke.increments"), std::string::npos) << bad.output;
}

// Pipelined one-way (the FEM one increment ahead) gives the sequential run's results bit for bit.
TEST(EndToEnd, PipelinedAndSequentialOneWayAgree) {
  const auto seq = scratch("pipeline_off"), pip = scratch("pipeline_on");
  ASSERT_EQ(run("run " + kSmall + out_flag(seq) + " --set run.pipeline=false").status, 0);
  ASSERT_EQ(run("run " + kSmall + out_flag(pip) + " --set run.pipeline=true").status, 0);
  H5File a((seq / "small_capsule/results.h5").string());
  H5File b((pip / "small_capsule/results.h5").string());
  EXPECT_EQ(read_all(a.id(), "/interface/coords"), read_all(b.id(), "/interface/coords"));
  EXPECT_EQ(read_all(a.id(), "/frames/frame_0002/position"),
            read_all(b.id(), "/frames/frame_0002/position"));
  EXPECT_EQ(read_all(a.id(), "/frames/frame_0002/angle"),
            read_all(b.id(), "/frames/frame_0002/angle"));
  const auto alignment_a = read_all(a.id(), "/metrics/alignment");
  const auto alignment_b = read_all(b.id(), "/metrics/alignment");
  ASSERT_EQ(alignment_a.size(), alignment_b.size());
  for (std::size_t i = 1; i < alignment_a.size(); ++i) EXPECT_EQ(alignment_a[i], alignment_b[i]);
}

// A service that dies mid-run: the orchestrator names it, the increment and the cause, and
// results.h5 holds every finished increment.
void expect_clean_failure(const std::string& fault, const std::string& service,
                          const std::string& cause, std::size_t finished_rows,
                          const std::string& extra = "") {
  std::string tag = fault;
  for (char& ch : tag)
    if (ch == ':') ch = '_';
  const auto dir = scratch("fault_" + tag);
  const Outcome o = run("run " + kSmall + out_flag(dir) + extra, "MUSHY_FAULT=" + fault);
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find(service), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("increment 3"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(cause), std::string::npos) << o.output;
  H5File h5((dir / "small_capsule/results.h5").string());
  const std::string status = string_attr(h5.id(), "/", "status");
  EXPECT_EQ(status.rfind("failed: ", 0), 0u) << status;
  EXPECT_EQ(read_all(h5.id(), "/metrics/alignment").size(), finished_rows);
  EXPECT_TRUE(std::filesystem::exists(dir / "small_capsule/alignment.png"));
}

TEST(EndToEnd, KilledDemServiceEndsTheRunCleanly) {
  expect_clean_failure("dem_advance:3:kill", "dem_service", "killed by signal 9", 3);
}

TEST(EndToEnd, CrashedFemServiceEndsTheRunCleanly) {
  expect_clean_failure("fem_advance:3:abort", "fem_service", "signal 6", 3);
}

TEST(EndToEnd, SilentDemServiceIsDetectedWithinTheLivenessBound) {
  const auto t0 = std::chrono::steady_clock::now();
  expect_clean_failure("dem_advance:3:hang", "dem_service", "did not answer", 3,
                       " --set transport.liveness=2s --set transport.heartbeat=0.2s "
                       "--set transport.retries=0");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(s, 30.0);
}

// Issue 17: a DEM stopped with SIGSTOP (the "hang" fault) was declared dead after 3 attempts
// of transport.liveness, but mushy exited only 11 s later (Shutdown retried against the
// stopped service, a 3 s wait, a 2 s SIGTERM grace), and the message said "for 2.0 s" after
// 6 s. Now: exit within one liveness of the verdict, the stated wait the measured one, and no
// dem_service left behind.
TEST(EndToEnd, StoppedDemServiceEndsTheRunSoonAfterTheVerdict) {
  const double liveness = 2.0;
  const auto dir = scratch("stopped_dem");
  std::vector<TimedLine> lines;
  const Outcome o = run_timed("run " + kSmall + out_flag(dir) +
                                  " --set output.progress=true --set output.plots=false"
                                  " --set transport.liveness=2s "
                                  "--set transport.heartbeat=0.2s --set transport.retries=2",
                              "MUSHY_FAULT=dem_advance:3:hang", lines);
  double before_hang = -1.0, verdict = -1.0;
  long pid = -1;
  std::string failure;
  for (const TimedLine& l : lines) {
    const auto at = l.text.find("dem_service (backend ");
    if (at != std::string::npos && l.text.find(", pid ") != std::string::npos)
      pid = std::stol(l.text.substr(l.text.find(", pid ") + 6));
    if (l.text.rfind("increment 2/4", 0) == 0) before_hang = l.at;
    if (l.text.find("mushy: run failed") != std::string::npos) {
      verdict = l.at;
      failure = l.text;
    }
  }
  // No orphan: the stopped service is gone once mushy has exited (else clean it up here).
  ASSERT_GT(pid, 0) << o.output;
  const bool orphan = std::filesystem::exists("/proc/" + std::to_string(pid));
  if (orphan) {
    ::kill(static_cast<pid_t>(pid), SIGCONT);
    ::kill(static_cast<pid_t>(pid), SIGKILL);
  }
  EXPECT_FALSE(orphan) << "dem_service pid " << pid << " outlived mushy";
  EXPECT_EQ(o.status, 1) << o.output;
  ASSERT_GE(before_hang, 0.0) << o.output;
  ASSERT_GE(verdict, 0.0) << o.output;
  // The verdict comes after the three attempts; mushy exits within one liveness of it (no plots
  // are drawn, so what follows the verdict is the kill, the results' close and the summary).
  const double waited = verdict - before_hang;
  EXPECT_GT(waited, 3 * liveness - 0.3) << o.output;
  // Before: 11.3 s (the Shutdown retried against the stopped service, then waits). Now the kill
  // is immediate; the bound leaves one more liveness for closing results on a loaded machine
  // or under the sanitizers.
  EXPECT_LT(o.seconds - verdict, 2 * liveness) << o.output;
  // The message states the time waited: ~6 s, not one liveness.
  const std::string head = "did not answer 'dem_advance' (sequence 8) for ";
  ASSERT_NE(failure.find(head), std::string::npos) << failure;
  const double stated = std::stod(failure.substr(failure.find(head) + head.size()));
  // Within 1 s: `waited` starts at the progress line, which a loaded machine prints late.
  EXPECT_NEAR(stated, waited, 1.0) << failure;
  EXPECT_NE(failure.find("(3 attempts of 2.0 s)"), std::string::npos) << failure;
}

// Issue 17: resuming a run that stopped before its results.h5 existed said "…/results.h5 does
// not exist: give the directory of a run", though it was the directory of a run. Now it says
// the run never started and how to start it; a folder that is not there is told apart.
TEST(EndToEnd, ResumeOfARunThatNeverStartedSaysHowToStartIt) {
  const auto dir = scratch("never_started");
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set fem.executable=/bin/false");
  ASSERT_EQ(o.status, 1) << o.output;
  const auto run_dir = dir / "small_capsule";
  ASSERT_TRUE(std::filesystem::is_directory(run_dir));
  ASSERT_FALSE(std::filesystem::exists(run_dir / "results.h5"));
  const Outcome r = run("resume " + run_dir.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("the run in " + run_dir.string() + " never started"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("see fem_service.log there"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("`mushy run <case file> --set run.output_dir=" + dir.string() +
                          " --set run.name=small_capsule`"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("give the directory of a run"), std::string::npos) << r.output;
  const Outcome missing = run("resume " + (dir / "no_such_run").string());
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find((dir / "no_such_run").string() + " is not a folder"),
            std::string::npos)
      << missing.output;
}

// Found by the kill campaign: the orchestrator killed while it was creating results.h5 left a
// 96-byte file; resume then failed with HDF5's diagnostic stack. It says the run never started
// (nothing was checkpointed), how to start it, and prints no HDF5 noise.
TEST(EndToEnd, ResumeAfterAKillDuringTheFirstWritesSaysTheRunNeverStarted) {
  const auto dir = scratch("killed_while_creating");
  ASSERT_EQ(run("run " + kSmall + out_flag(dir)).status, 0);
  const auto run_dir = dir / "small_capsule";
  std::filesystem::resize_file(run_dir / "results.h5", 96);
  std::filesystem::remove(run_dir / "checkpoint.log");
  const Outcome r = run("resume " + run_dir.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("never started: its results.h5 is incomplete"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("truncated or damaged"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Start it again with `mushy run"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("HDF5-DIAG"), std::string::npos) << r.output;
}

// Issue 17: metrics.grid = [1000, 1000] on 40 grains was taken and wrote a 320 MB results.h5
// and a 21 MB summary.txt. Now a grid of more cells than grains is refused before anything
// runs, naming the key and the maximum, and summary.txt prints only a grid that can be read.
TEST(EndToEnd, MetricsGridIsBoundedByTheGrainsAndTheSummaryStaysReadable) {
  const auto refused = scratch("grid_refused");
  for (const char* command : {"validate ", "run "}) {
    const Outcome o = run(command + kSmall + out_flag(refused) + " --set metrics.grid=[1000,1000]");
    EXPECT_EQ(o.status, 2) << command << o.output;
    EXPECT_NE(o.output.find("metrics.grid = [1000, 1000] has 1000000 cells, more than the 40 "
                            "grains (grains.count): at most 40 cells"),
              std::string::npos)
        << command << o.output;
  }
  EXPECT_TRUE(std::filesystem::is_empty(refused)) << "a refused case must not start a run";
  // As many cells as grains is allowed; too wide to read, the summary says where they are.
  const auto dir = scratch("grid_wide");
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set metrics.grid=[40,1]");
  ASSERT_EQ(o.status, 0) << o.output;
  const auto summary = dir / "small_capsule/summary.txt";
  std::ifstream in(summary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("Distribution of A at the end (40 x 1 cells"), std::string::npos) << text;
  EXPECT_NE(text.find("(more than 24 x 40 cells: not printed here; the values are in "
                      "results.h5, /distribution/alignment, count"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("grains per cell:"), std::string::npos) << text;
  EXPECT_LT(std::filesystem::file_size(summary), 20000u);
  // The default 4 x 4 grid is still printed.
  const auto small = scratch("grid_default");
  ASSERT_EQ(run("run " + kSmall + out_flag(small)).status, 0);
  std::ifstream in4(small / "small_capsule/summary.txt");
  const std::string text4((std::istreambuf_iterator<char>(in4)), {});
  EXPECT_NE(text4.find("grains per cell:"), std::string::npos) << text4;
}

TEST(EndToEnd, BadCaseFilesAreRefusedWithTheirMessageAndNoRun) {
  struct Bad {
    const char* file;
    const char* message;
  };
  for (const Bad& b : {Bad{"unknown_key.toml", "unknown key"}, Bad{"bad_unit.toml", "unit"},
                       Bad{"solid_fraction_120.toml", "120 %"},
                       Bad{"solid_fraction_95_1.toml", "grains.solid_fraction = 95.1 %"},
                       Bad{"negative_stiffness.toml", "normal_stiffness"},
                       // Issue 17: ran to "completed" with 0 DEM steps per increment.
                       Bad{"die_speed_1e-300.toml", "stroke.die_speed = 1e-300 mm/s: must be in"},
                       Bad{"stiffness_overflow.toml", "is inf in SI units, not a finite number"}}) {
    const auto dir = scratch(std::string("bad_") + b.file);
    const Outcome o = run("run " + (kSource / "cases/bad" / b.file).string() + out_flag(dir));
    EXPECT_EQ(o.status, 2) << b.file << ": " << o.output;
    EXPECT_NE(o.output.find(b.message), std::string::npos) << b.file << ": " << o.output;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a refused case must not start a run";
  }
}

// Issue 17: these aborted `mushy run` with an uncaught filesystem_error, and validate took them.
// Now both refuse them naming the key; nothing is made or started.
TEST(EndToEnd, OutputFolderThatCannotBeMadeIsRefusedByValidateAndRun) {
  struct Bad {
    std::string set, message;
  };
  const std::string long_name(300, 'r');
  for (const Bad& b :
       {Bad{"run.name=" + long_name, "run.name = '" + long_name + "': has 300 characters"},
        Bad{"run.output_dir=/proc", "run.output_dir = '/proc': '/proc' is on a kernel file"},
        Bad{"run.output_dir=/dev/null", "run.output_dir = '/dev/null': exists and is not a"}}) {
    for (const char* command : {"validate ", "run "}) {
      const Outcome o = run(command + kSmall + " --set " + b.set);
      EXPECT_EQ(o.status, 2) << command << b.set << ": " << o.output;
      EXPECT_NE(o.output.find(b.message), std::string::npos) << command << b.set << o.output;
      EXPECT_EQ(o.output.find("filesystem"), std::string::npos) << o.output;
    }
  }
  // What validate cannot see: a file where the run's folder would be. The run refuses it
  // before it starts a service.
  const auto dir = scratch("taken_name");
  std::FILE* f = std::fopen((dir / "taken").c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set run.name=taken");
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("cannot make the run's folder " + (dir / "taken").string() +
                          " (run.output_dir = '" + dir.string() + "', run.name = 'taken')"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("Nothing was started"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("starting"), std::string::npos) << o.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "taken"));
}

// Issue 17: "95 %" passed validate and the DEM refused it (95 x 0.01 is an ulp above 0.95); now
// the two agree: 95 % runs, 95.1 % is refused by validate naming the key.
TEST(EndToEnd, NinetyFivePercentSolidFractionRunsAndJustAboveIsRefused) {
  const auto dir = scratch("solid_fraction_95");
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set grains.solid_fraction=95%");
  EXPECT_EQ(o.status, 0) << o.output;
  const Outcome over = run("validate " + kSmall + " --set grains.solid_fraction=95.1%");
  EXPECT_EQ(over.status, 2) << over.output;
  EXPECT_NE(over.output.find("grains.solid_fraction = 95.1 %: must be in (0 %, 95 %]"),
            std::string::npos)
      << over.output;
}

TEST(EndToEnd, BadOverrideIsRefusedLikeTheFile) {
  const Outcome o = run("validate " + kSmall + " --set grains.solid_fraction=120%");
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.output.find("grains.solid_fraction"), std::string::npos) << o.output;
}

TEST(EndToEnd, ValidateSaysWhatWouldRun) {
  const Outcome o = run("validate " + kSmall);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("fem_kinematic"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("dem_service"), std::string::npos) << o.output;
}

TEST(EndToEnd, UnstableTimeStepIsRejectedBeforeTheStroke) {
  const auto dir = scratch("dt");
  const Outcome o = run("run " + kSmall + out_flag(dir) + " --set time.time_step=1ms");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("exceeds the critical time step"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("dem_setup"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace mushy::e2e
