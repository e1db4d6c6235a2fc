#include "orchestrator/batch/local_runs.h"

#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

extern char** environ;

namespace mushy::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kRecord = "pool.record";

// `mushy resume` exits 2 when the folder holds nothing it can continue (a start that never got
// to its first checkpoint): the job then starts afresh.
constexpr int kNothingToResume = 2;

// How a job starts now: fresh, or from the checkpoint an earlier pool's process left.
struct Launch {
  std::vector<std::string> argv;
  bool resume = false;
};

Launch plan_launch(const PoolJob& job, const fs::path& mushy, bool fresh) {
  if (!fresh && resumable(job.folder))
    return {{mushy.string(), "resume", job.folder.string()}, true};
  // Nothing to continue: what is there is a start that got nowhere.
  std::error_code ec;
  fs::remove_all(job.folder, ec);
  std::vector<std::string> argv = {mushy.string(), "run", job.case_file.string()};
  for (const auto& s : job.sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const fs::path parent = job.folder.parent_path().empty() ? "." : job.folder.parent_path();
  argv.insert(argv.end(), {"--set", "run.output_dir=" + parent.string(), "--set",
                           "run.name=" + job.folder.filename().string()});
  return {argv, false};
}

// This process's environment without an MPI launcher's variables: a run (and the deal.II FEM
// service it starts, which initialises MPI) must not take itself for a rank of the launcher's
// job. With the cores it may use (MUSHY_RUN_CORES, read by the DEM's run.threads = 0) when
// several runs share them.
std::vector<std::string> run_environment(std::size_t run_cores) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    if (v.starts_with("OMPI_") || v.starts_with("PMIX_") || v.starts_with("PMI_")) continue;
    if (run_cores > 0 && v.starts_with("MUSHY_RUN_CORES=")) continue;
    env.push_back(v);
  }
  if (run_cores > 0) env.push_back("MUSHY_RUN_CORES=" + std::to_string(run_cores));
  return env;
}

std::size_t bound_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return static_cast<std::size_t>(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

// Starts argv with stdout and stderr appended to log; dies with this process. Everything the
// child needs is made before fork: an MPI process has threads, so the child may not allocate.
pid_t start_process(const std::vector<std::string>& argv, const fs::path& log,
                    std::size_t run_cores) {
  fs::create_directories(log.parent_path());
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::vector<std::string> env = run_environment(run_cores);
  std::vector<char*> envp;
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A killed study must not leave its runs going (a restart would run them twice).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int null = open("/dev/null", O_RDONLY);
    if (fd < 0 || null < 0) _exit(127);
    dup2(null, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    execve(args[0], args.data(), envp.data());
    _exit(127);
  }
  return pid;
}

// The run's own verdict: the last "mushy: ..." or "error" line of its log.
std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, best;
  while (std::getline(in, line))
    if (line.find("error") != std::string::npos || line.find("failed") != std::string::npos ||
        line.rfind("mushy", 0) == 0)
      best = line;
  return best.empty() ? "no error line in " + log.string() : best;
}

void write_record(const fs::path& folder, const PoolResult& r) {
  const fs::path tmp = folder / (std::string(kRecord) + ".tmp");
  {
    std::ofstream out(tmp);
    out.precision(17);
    out << "exit " << r.exit_code << "\ncpu_time " << r.cpu_time << "\nwall_time " << r.wall_time
        << "\nresumed " << (r.resumed ? 1 : 0) << "\nstatus " << r.status << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, folder / kRecord);  // whole or absent, whenever the pool is killed
}

}  // namespace

bool resumable(const fs::path& folder) {
  return fs::exists(folder / "results.h5") && fs::exists(folder / "checkpoint.log") &&
         fs::file_size(folder / "checkpoint.log") > 0;
}

bool read_pool_record(const fs::path& folder, PoolResult& out) {
  std::ifstream in(folder / kRecord);
  if (!in) return false;
  PoolResult r;
  std::string key;
  bool have_status = false;
  while (in >> key) {
    if (key == "exit")
      in >> r.exit_code;
    else if (key == "cpu_time")
      in >> r.cpu_time;
    else if (key == "wall_time")
      in >> r.wall_time;
    else if (key == "resumed")
      in >> r.resumed;
    else if (key == "status") {
      in >> std::ws;
      std::getline(in, r.status);
      have_status = true;
    }
  }
  if (!have_status) return false;
  r.reused = true;
  out = r;
  return true;
}

LocalRuns::LocalRuns(std::function<void(const std::string&)> say, std::size_t slots)
    : say_(std::move(say)),
      run_cores_(slots > 0 ? std::max<std::size_t>(1, bound_cores() / slots) : 0) {}

LocalRuns::~LocalRuns() {
  // Left only when the pool stops early (an error): no record, so a pool started again resumes.
  for (const auto& [pid, a] : active_) kill(pid, SIGKILL);
  for (const auto& [pid, a] : active_) waitpid(pid, nullptr, 0);
}

void LocalRuns::start(std::size_t id, const PoolJob& job, const fs::path& mushy) {
  launch(id, job, mushy, false);
}

void LocalRuns::launch(std::size_t id, const PoolJob& job, const fs::path& mushy, bool fresh) {
  const Launch l = plan_launch(job, mushy, fresh);
  const pid_t pid = start_process(l.argv, job.folder / "run.log", run_cores_);
  active_[pid] = {id, job, mushy, Clock::now(), l.resume, fresh};
}

std::optional<LocalFinish> LocalRuns::reap(bool block) {
  if (active_.empty()) return std::nullopt;
  int status = 0;
  rusage ru{};
  const pid_t pid = wait4(-1, &status, block ? 0 : WNOHANG, &ru);
  if (pid == 0) return std::nullopt;
  if (pid < 0) {
    if (errno == EINTR) return std::nullopt;
    throw std::runtime_error(std::string("waiting for a run: ") + std::strerror(errno));
  }
  const auto it = active_.find(pid);
  if (it == active_.end()) return std::nullopt;  // not one of ours
  const Active a = it->second;
  active_.erase(it);
  LocalFinish f{a.id, {}};
  PoolResult& r = f.result;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.wall_time = std::chrono::duration<double>(Clock::now() - a.started).count();
  r.cpu_time = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
               1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
  r.resumed = a.resume;
  if (a.resume && r.exit_code == kNothingToResume && !a.fresh) {
    if (say_) say_(a.job.label + ": nothing to resume, starting it afresh");
    launch(a.id, a.job, a.mushy, true);
    return std::nullopt;
  }
  const fs::path log = a.job.folder / "run.log";
  if (r.exit_code == 0)
    r.status = "completed";
  else if (WIFSIGNALED(status))
    r.status = "failed: killed by signal " + std::to_string(WTERMSIG(status));
  else
    r.status = "failed: " + last_error_line(log);
  // A run killed from outside did not finish: no record, so a pool started again resumes it.
  if (WIFEXITED(status)) write_record(a.job.folder, r);
  return f;
}

}  // namespace mushy::batch
