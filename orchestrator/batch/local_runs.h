// The runs of one process: each a `mushy run` (or `mushy resume`) child in its own folder, with
// its own services. The pool (run_pool) starts them here on rank 0 and, under an MPI launcher,
// each worker rank starts the ones it is handed the same way (mpi_ranks).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "orchestrator/batch/run_pool.h"

namespace mushy::batch {

// A run that ended: the job's id (its index in the pool) and what it left.
struct LocalFinish {
  std::size_t id = 0;
  PoolResult result;
};

// True when a job's folder holds a checkpoint its run can continue from.
bool resumable(const std::filesystem::path& folder);

class LocalRuns {
 public:
  // slots: the runs this process starts at once; each is told its share of the cores
  // (MUSHY_RUN_CORES, what the DEM's run.threads = 0 uses). 0: the runs are not told.
  explicit LocalRuns(std::function<void(const std::string&)> say = {}, std::size_t slots = 0);
  LocalRuns(const LocalRuns&) = delete;
  LocalRuns& operator=(const LocalRuns&) = delete;
  ~LocalRuns();

  // Starts the job (resuming it when its folder allows); throws when no process can be started.
  void start(std::size_t id, const PoolJob& job, const std::filesystem::path& mushy);
  std::size_t active() const { return active_.size(); }
  // A run that ended and wrote its record, or nothing: none ended yet (block: waits for one
  // process), or the one that ended had nothing to resume and was started afresh.
  std::optional<LocalFinish> reap(bool block);

 private:
  struct Active {
    std::size_t id;
    PoolJob job;
    std::filesystem::path mushy;
    std::chrono::steady_clock::time_point started;
    bool resume;
    bool fresh;
  };
  void launch(std::size_t id, const PoolJob& job, const std::filesystem::path& mushy, bool fresh);

  std::function<void(const std::string&)> say_;
  std::size_t run_cores_;
  std::map<pid_t, Active> active_;
};

}  // namespace mushy::batch
