// Runs many cases at once, each as its own `mushy run` process (which starts its own services)
// in its own folder, up to `jobs` at a time. What a run leaves is kept: a pool started again
// over the same folders reuses every run that finished (pool.record), resumes one that stopped
// at a checkpoint and reruns one that stopped before it had any. A failed run is recorded with
// its error and does not stop the others. Used by `mushy study` (and the sweeps of chapter 3).
// Under mpirun or srun (mpi_ranks.h) the runs go to every rank as its slots free up, `jobs`
// being the runs at once on each rank; the results are the same.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace mushy::batch {

struct PoolJob {
  std::string label;             // for the progress lines: "time.safety=0.1, seed 2"
  std::filesystem::path folder;  // the run's folder: <run.output_dir>/<run.name>
  std::filesystem::path case_file;
  std::vector<std::string> sets;  // overrides; run.output_dir and run.name are added
};

struct PoolResult {
  std::string status;    // "completed" or "failed: <the run's last error line>"
  int exit_code = -1;    // of the last process (128 + signal when killed)
  double cpu_time = 0;   // s, user + system of the run and its services
  double wall_time = 0;  // s
  bool resumed = false;  // continued from a checkpoint: the times are the last process's
  bool reused = false;   // finished before this pool started: times as recorded then
};

struct PoolOptions {
  std::size_t jobs = 0;         // 0: every core (under MPI: per rank, its cores)
  std::filesystem::path mushy;  // the mushy executable; empty: the one beside this process
  std::function<void(const std::string&)> say;  // progress lines; empty: quiet
};

// Runs (or reuses) every job; results in the order of `jobs`. Throws only when a process cannot
// be started at all.
std::vector<PoolResult> run_pool(const std::vector<PoolJob>& jobs, const PoolOptions& options);

// The record a finished run leaves in its folder (pool.record), or false when it has none.
bool read_pool_record(const std::filesystem::path& folder, PoolResult& out);

}  // namespace mushy::batch
