// The kill campaign (issue 17), kept as a test: a small run is started again and again and one
// of its processes (the orchestrator, the FEM or the DEM) is killed with SIGKILL at a random
// moment. Each time: a named error (or the run had already finished), no orphan process, and a
// `mushy resume` that ends bit-identical to the uninterrupted run.
//
// Label "long". 9 kills by default; MUSHY_KILL_TRIALS=25 MUSHY_KILL_SEED=7 for a campaign.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_command.h"
#include "tests/results/h5_read.h"

extern char** environ;

namespace mushy::e2e {
namespace {

using Clock = std::chrono::steady_clock;
using namespace results::testing;
const std::string kSmall = (kSource / "cases/tests/small_capsule.toml").string();

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The children of `parent` now (from /proc/<pid>/stat, field 4).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = read_file(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return out;
}

std::string command_of(pid_t pid) {
  std::string c = read_file("/proc/" + std::to_string(pid) + "/cmdline");
  return c.substr(0, c.find('\0'));
}

bool alive(pid_t pid) {
  // Reap it if it was reparented to us (we are the subreaper) and has ended.
  int status = 0;
  (void)::waitpid(pid, &status, WNOHANG);
  return ::kill(pid, 0) == 0;
}

struct Started {
  pid_t pid = -1;
  std::filesystem::path output;
};

Started start_run(const std::filesystem::path& out_dir, const std::filesystem::path& log) {
  const std::string mushy = (kBin / "mushy").string();
  std::vector<std::string> args = {mushy, "run", kSmall, "--set",
                                   "run.output_dir=" + out_dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  Started s;
  s.output = log;
  if (posix_spawn(&s.pid, mushy.c_str(), &actions, nullptr, argv.data(), environ) != 0) s.pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return s;
}

const char* kSeries[] = {"/metrics/alignment", "/interface/coords", "/metrics/magnet_pressure"};

TEST(KillCampaign, EveryKillEndsNamedWithoutOrphansAndResumesBitIdentical) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);  // orphans come to us: we can see them go
  const auto reference = scratch("kill_reference");
  const auto t0 = Clock::now();
  const Outcome whole = run("run " + kSmall + " --set run.output_dir=" + reference.string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  H5File a((reference / "small_capsule/results.h5").string());

  const std::uint64_t trials = env_or("MUSHY_KILL_TRIALS", 9);
  std::mt19937_64 rng(env_or("MUSHY_KILL_SEED", 1));
  const char* victims[] = {"mushy", "fem_service", "dem_service"};
  int killed = 0, finished_first = 0, resumed = 0, never_started = 0;
  for (std::uint64_t t = 0; t < trials; ++t) {
    const std::string victim = victims[t % 3];
    const double at = std::uniform_real_distribution<double>(0.05, 0.95 * seconds)(rng);
    SCOPED_TRACE("trial " + std::to_string(t) + ": kill " + victim + " at " + std::to_string(at) +
                 " s");
    const auto dir = scratch("kill_trial");
    const Started s = start_run(dir, dir / "mushy.out");
    ASSERT_GT(s.pid, 0);
    std::vector<pid_t> services;
    const auto kill_at = Clock::now() + std::chrono::duration<double>(at);
    bool sent = false;
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(120);
    while (true) {
      for (pid_t c : children_of(s.pid))
        if (std::find(services.begin(), services.end(), c) == services.end()) services.push_back(c);
      if (!sent && Clock::now() >= kill_at) {
        sent = true;
        pid_t target = victim == "mushy" ? s.pid : -1;
        for (pid_t c : services)
          if (victim != "mushy" && alive(c) &&
              command_of(c).find(victim == "fem_service" ? "fem_" : "dem_service") !=
                  std::string::npos)
            target = c;
        if (target > 0) ::kill(target, SIGKILL);
      }
      const pid_t w = ::waitpid(s.pid, &status, WNOHANG);
      if (w == s.pid) break;
      ASSERT_LT(Clock::now(), deadline) << "the run did not end within 120 s";
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const std::string output = read_file(s.output);
    // No orphans: every service this run started is gone within 5 s of its end.
    for (pid_t c : services) {
      const auto until = Clock::now() + std::chrono::seconds(5);
      while (alive(c) && Clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      EXPECT_FALSE(alive(c)) << "orphan: pid " << c << " (" << command_of(c) << ")";
    }
    const auto run_dir = dir / "small_capsule";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      ++finished_first;  // the kill came after the run's end (or hit nothing)
    } else {
      ++killed;
      if (victim == "mushy") {
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << output;
      } else {
        // The orchestrator names the dead service and how it died.
        EXPECT_EQ(WEXITSTATUS(status), 1) << output;
        EXPECT_NE(output.find(victim), std::string::npos) << output;
        EXPECT_NE(output.find("killed by signal 9"), std::string::npos) << output;
      }
      const Outcome r = run("resume " + run_dir.string());
      if (!std::filesystem::exists(run_dir)) {
        // Killed before it made its folder (an early kill on a busy machine): nothing to resume,
        // and resume says the folder is not there.
        ++never_started;
        EXPECT_NE(r.output.find("is not a folder"), std::string::npos) << r.output;
        continue;
      }
      if (!std::filesystem::exists(run_dir / "results.h5") ||
          r.output.find("never started") != std::string::npos) {
        ++never_started;  // killed before the run had anything to resume from
        EXPECT_NE(r.output.find("never started"), std::string::npos) << r.output;
        continue;
      }
      if (r.output.find("has completed") != std::string::npos) {
        // Killed after its last increment, while writing its outputs: the results are whole,
        // and resume says how to write what is missing.
        ++finished_first;
        --killed;
        if (!std::filesystem::exists(run_dir / "summary.txt")) {
          EXPECT_NE(r.output.find("`mushy plot "), std::string::npos) << r.output;
        }
      } else {
        ASSERT_EQ(r.status, 0) << r.output;
        ++resumed;
      }
    }
    H5File b((run_dir / "results.h5").string());
    EXPECT_EQ(string_attr(b.id(), "/", "status"), "completed");
    for (const char* series : kSeries)
      EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
  }
  RecordProperty("kills", killed);
  RecordProperty("resumed", resumed);
  RecordProperty("never_started", never_started);
  RecordProperty("finished_before_the_kill", finished_first);
  std::printf(
      "%llu trials over a %.1f s run: %d killed (%d resumed bit-identical, %d before "
      "anything to resume), %d finished before the kill\n",
      static_cast<unsigned long long>(trials), seconds, killed, resumed, never_started,
      finished_first);
  EXPECT_GT(killed, 0);
}

}  // namespace
}  // namespace mushy::e2e
