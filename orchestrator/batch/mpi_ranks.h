// `mushy sweep` and `mushy study` under an MPI launcher (mpirun, srun): the pool's runs spread
// over the ranks (docs/cluster.md). Rank 0 runs the command as it would alone and hands each
// run to a rank with a free slot (itself included) as slots free up; ranks >= 1 only serve:
// they start what they are handed as their own `mushy run` children (each with its own
// services on loopback, on that rank's node) and send back the result. Run folders must be on
// a filesystem every rank sees. No other command, and no run or service, initialises MPI.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <vector>

#include "orchestrator/batch/local_runs.h"
#include "orchestrator/batch/run_pool.h"

namespace mushy::batch::mpi {

// True when an MPI launcher started this process (its environment says so).
bool launched();

// Initialises MPI (every rank calls it, once). Throws when MPI cannot start.
void init(int& argc, char**& argv);
// True after init: the pool then spreads its runs over the ranks.
bool active();
int rank();
int size();
// The runs each rank takes at once when --jobs is not given: the cores it may use (its
// affinity mask, as the launcher bound it), shared with the other ranks on its node.
const std::vector<std::size_t>& default_slots();

// Ranks >= 1: serves rank 0 until it says stop, then finalises. Returns the exit status.
int serve();
// Rank 0: tells every rank to stop and finalises (the command's normal end).
void finish();
// Rank 0, on an error it cannot return from: ends every rank at once.
[[noreturn]] void abort_all(int code);

// Rank 0's side of a job on rank `to` >= 1 (mushy: the executable it starts).
void send_job(int to, std::size_t id, const PoolJob& job, const std::filesystem::path& mushy);
// A result a rank sent back, if one has arrived; `from` is the rank.
std::optional<LocalFinish> poll_result(int& from);

}  // namespace mushy::batch::mpi
