#pragma once
// Runs the real executables (orchestrator, services) as a user would, for end-to-end tests.
#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mushy::e2e {

inline const std::filesystem::path kBin = MUSHY_BIN_DIR;
inline const std::filesystem::path kSource = MUSHY_SOURCE_DIR;

struct Outcome {
  int status = -1;       // exit status (or 128 + signal)
  std::string output;    // stdout and stderr together
  double seconds = 0.0;  // wall time
};

// A shell command line as it is, its stdout and stderr together.
inline Outcome run_shell(const std::string& cmd) {
  const auto t0 = std::chrono::steady_clock::now();
  Outcome o;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return o;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) o.output += buf.data();
  const int st = pclose(pipe);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

// `env` is prefixed to the command line (e.g. "MUSHY_FAULT=dem_advance:3:kill").
inline Outcome run(const std::string& args, const std::string& env = "") {
  return run_shell(env + " timeout 300 " + (kBin / "mushy").string() + " " + args + " 2>&1");
}

// `mushy ARGS` started in the background, its output into `log`; its pid (0 if it did not
// start), for the tests that kill it.
inline int start_in_background(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd =
      (kBin / "mushy").string() + " " + args + " > " + log.string() + " 2>&1 & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return 0;
  int pid = 0;
  if (std::fscanf(p, "%d", &pid) != 1) pid = 0;
  pclose(p);
  return pid;
}

// A line of output and when it arrived, in s since the command started.
struct TimedLine {
  double at = 0.0;
  std::string text;
};

// run(), with each line's arrival time (the services' progress and failure lines are flushed
// as they happen, so these time the run's stages).
inline Outcome run_timed(const std::string& args, const std::string& env,
                         std::vector<TimedLine>& lines) {
  const std::string cmd = env + " timeout 300 " + (kBin / "mushy").string() + " " + args + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [&t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Outcome o;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return o;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe)) {
    o.output += buf.data();
    lines.push_back({since(), buf.data()});
  }
  const int st = pclose(pipe);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  o.seconds = since();
  return o;
}

// A fresh, empty output folder per test, and per build tree: two checkouts (git worktrees)
// testing at once must not share one (seen: a golden run's results.h5 locked by another's).
inline std::filesystem::path scratch(const std::string& name) {
  const std::string tree = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("mushy_e2e_" + std::to_string(std::hash<std::string>{}(tree) % 100000) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mushy::e2e
