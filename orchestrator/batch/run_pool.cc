#include "orchestrator/batch/run_pool.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "orchestrator/service_handle.h"

namespace mushy::batch {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kRecord = "pool.record";

// How a job starts now: fresh, or from the checkpoint an earlier pool's process left.
struct Launch {
  std::vector<std::string> argv;
  bool resume = false;
};

Launch plan_launch(const PoolJob& job, const fs::path& mushy, bool fresh) {
  const bool resumable = !fresh && fs::exists(job.folder / "results.h5") &&
                         fs::exists(job.folder / "checkpoint.log") &&
                         fs::file_size(job.folder / "checkpoint.log") > 0;
  if (resumable) return {{mushy.string(), "resume", job.folder.string()}, true};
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

// Starts argv with stdout and stderr appended to log; dies with this process.
pid_t start(const std::vector<std::string>& argv, const fs::path& log) {
  fs::create_directories(log.parent_path());
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // A killed study must not leave its runs going (a restart would run them twice).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int null = open("/dev/null", O_RDONLY);
    if (fd < 0 || null < 0) _exit(127);
    dup2(null, 0);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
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

struct Active {
  std::size_t index;
  Clock::time_point started;
  bool resume;
};

// `mushy resume` exits 2 when the folder holds nothing it can continue (a start that never got
// to its first checkpoint): the job then starts afresh.
constexpr int kNothingToResume = 2;

}  // namespace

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

std::vector<PoolResult> run_pool(const std::vector<PoolJob>& jobs, const PoolOptions& options) {
  const fs::path mushy =
      options.mushy.empty() ? orchestrator::executable_dir() / "mushy" : options.mushy;
  std::size_t width = options.jobs;
  if (width == 0) width = std::max(1u, std::thread::hardware_concurrency());
  auto say = [&](const std::string& s) {
    if (options.say) options.say(s);
  };
  std::vector<PoolResult> results(jobs.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (!read_pool_record(jobs[i].folder, results[i])) todo.push_back(i);
  const std::size_t reused = jobs.size() - todo.size();
  if (reused > 0)
    say(std::to_string(reused) + " of " + std::to_string(jobs.size()) +
        " runs finished before: reused");

  std::map<pid_t, Active> active;
  std::vector<bool> fresh(jobs.size(), false);
  std::size_t next = 0, done = reused;
  while (next < todo.size() || !active.empty()) {
    while (next < todo.size() && active.size() < width) {
      const std::size_t i = todo[next++];
      const Launch l = plan_launch(jobs[i], mushy, fresh[i]);
      const pid_t pid = start(l.argv, jobs[i].folder / "run.log");
      active[pid] = {i, Clock::now(), l.resume};
      say("started " + jobs[i].label + (l.resume ? " (resumed from its checkpoint)" : ""));
    }
    int status = 0;
    rusage ru{};
    const pid_t pid = wait4(-1, &status, 0, &ru);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waiting for a run: ") + std::strerror(errno));
    }
    const auto it = active.find(pid);
    if (it == active.end()) continue;  // not one of ours
    const Active a = it->second;
    active.erase(it);
    PoolResult& r = results[a.index];
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.wall_time = std::chrono::duration<double>(Clock::now() - a.started).count();
    r.cpu_time = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                 1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    r.resumed = a.resume;
    if (a.resume && r.exit_code == kNothingToResume && !fresh[a.index]) {
      fresh[a.index] = true;
      todo.push_back(a.index);
      say(jobs[a.index].label + ": nothing to resume, starting it afresh");
      continue;
    }
    const fs::path log = jobs[a.index].folder / "run.log";
    if (r.exit_code == 0)
      r.status = "completed";
    else if (WIFSIGNALED(status))
      r.status = "failed: killed by signal " + std::to_string(WTERMSIG(status));
    else
      r.status = "failed: " + last_error_line(log);
    // A run killed from outside did not finish: no record, so a pool started again resumes it.
    if (WIFEXITED(status)) write_record(jobs[a.index].folder, r);
    ++done;
    std::ostringstream line;
    line.precision(3);
    line << "[" << done << "/" << jobs.size() << "] " << jobs[a.index].label << ": " << r.status
         << " (CPU " << r.cpu_time << " s, wall " << r.wall_time << " s)";
    say(line.str());
  }
  return results;
}

}  // namespace mushy::batch
