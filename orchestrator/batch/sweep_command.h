// `mushy sweep SWEEP.toml [--set ...] [--seeds N] [--jobs N] [--out DIR] [--dry-run]`: thesis
// ch. 3's search for working conditions. one-factor: each factor's levels in turn, the earlier
// factors at their chosen levels, the later at the case's own; grid: every combination. Runs
// go through the pool (run_pool.h): resumable, a failed run recorded and the others going on.
// Writes sweep.h5 and sweep.txt into the sweep's folder.
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace mushy::batch {

struct SweepCommand {
  std::filesystem::path file;
  std::vector<std::string> sets;  // after the file's [set]
  std::size_t seeds = 0;          // 0: the file's
  std::size_t jobs = 0;           // 0: every core
  std::filesystem::path out;      // empty: <run.output_dir>/<sweep file stem>_sweep
  bool dry_run = false;
};

// 0: every run completed; 1: some failed (the sweep is still written); 2: bad input.
int run_sweep(const SweepCommand& command, std::ostream& out, std::ostream& err);

}  // namespace mushy::batch
