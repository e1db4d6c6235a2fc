#include "orchestrator/batch/run_pool.h"

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include "orchestrator/batch/local_runs.h"
#include "orchestrator/batch/mpi_ranks.h"
#include "orchestrator/service_handle.h"

namespace mushy::batch {

namespace fs = std::filesystem;

std::vector<PoolResult> run_pool(const std::vector<PoolJob>& jobs, const PoolOptions& options) {
  const fs::path mushy =
      options.mushy.empty() ? orchestrator::executable_dir() / "mushy" : options.mushy;
  auto say = [&](const std::string& s) {
    if (options.say) options.say(s);
  };
  // Slots: the runs each rank takes at once. Alone, one rank (this process) of --jobs or every
  // core; under MPI, --jobs (or its cores) on every rank.
  const bool spread = mpi::active();
  const std::size_t ranks = spread ? static_cast<std::size_t>(mpi::size()) : 1;
  std::vector<std::size_t> slots(ranks, options.jobs);
  for (std::size_t r = 0; r < ranks; ++r)
    if (slots[r] == 0)
      slots[r] =
          spread ? mpi::default_slots()[r] : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::size_t> busy(ranks, 0);

  std::vector<PoolResult> results(jobs.size());
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (!read_pool_record(jobs[i].folder, results[i])) todo.push_back(i);
  const std::size_t reused = jobs.size() - todo.size();
  if (reused > 0)
    say(std::to_string(reused) + " of " + std::to_string(jobs.size()) +
        " runs finished before: reused");

  LocalRuns local(options.say, slots[0]);
  std::size_t next = 0, done = reused, running = 0;
  auto finished = [&](const LocalFinish& f, std::size_t on) {
    --busy[on];
    --running;
    results[f.id] = f.result;
    ++done;
    std::ostringstream line;
    line.precision(3);
    line << "[" << done << "/" << jobs.size() << "] " << jobs[f.id].label << ": " << f.result.status
         << " (CPU " << f.result.cpu_time << " s, wall " << f.result.wall_time << " s"
         << (ranks > 1 ? ", rank " + std::to_string(on) : std::string()) << ")";
    say(line.str());
  };
  while (next < todo.size() || running > 0) {
    // The next run to the least loaded rank with a free slot (rank 0 first on a tie).
    for (;;) {
      std::size_t to = ranks;
      for (std::size_t r = 0; r < ranks; ++r)
        if (busy[r] < slots[r] && (to == ranks || busy[r] * slots[to] < busy[to] * slots[r]))
          to = r;
      if (next == todo.size() || to == ranks) break;
      const std::size_t i = todo[next++];
      say("started " + jobs[i].label +
          (resumable(jobs[i].folder) ? " (resumed from its checkpoint)" : "") +
          (ranks > 1 ? " on rank " + std::to_string(to) : std::string()));
      if (to == 0)
        local.start(i, jobs[i], mushy);
      else
        mpi::send_job(static_cast<int>(to), i, jobs[i], mushy);
      ++busy[to];
      ++running;
    }
    if (!spread) {
      // Alone: sleep in wait4 until a run ends.
      if (const auto f = local.reap(true)) finished(*f, 0);
      continue;
    }
    bool any = false;
    while (const auto f = local.reap(false)) {
      finished(*f, 0);
      any = true;
    }
    int from = 0;
    while (const auto f = mpi::poll_result(from)) {
      finished(*f, static_cast<std::size_t>(from));
      any = true;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return results;
}

}  // namespace mushy::batch
