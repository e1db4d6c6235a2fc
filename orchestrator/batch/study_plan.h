// What `mushy study` will run: the case once per knob level and seed, one knob varied at a
// time (the others as the case sets them), each run in its own folder under the study's.
// Every setting is checked before anything starts (a bad level names the key, the level and
// what is allowed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "orchestrator/batch/run_pool.h"
#include "orchestrator/results/study_data.h"

namespace mushy::batch {

// One --vary: a key and its levels as written ("time.safety=0.3,0.1,0.03").
struct Vary {
  std::string key;
  std::vector<std::string> levels;
};

// Throws std::invalid_argument naming what is wrong (no '=', an empty level, a repeated level).
Vary parse_vary(const std::string& spec);

struct StudyOptions {
  std::filesystem::path case_file;
  std::vector<std::string> sets;  // --set, for every run
  std::vector<Vary> vary;
  std::size_t seeds = 3;      // seeds 1..seeds (run.seed)
  std::filesystem::path out;  // empty: <run.output_dir>/<run.name>_study
};

struct StudyPlan {
  std::filesystem::path out;
  results::StudyData data;  // case, levels (no observables yet), knobs (levels ordered), runs
  // One per distinct setting: levels of several knobs that leave the case the same (each at
  // the case's own value, say) share their runs. run_job[i] is data.runs[i]'s job.
  std::vector<PoolJob> jobs;
  std::vector<std::size_t> run_job;
};

// Throws std::invalid_argument (options) or mushy::CaseError (a level the case refuses).
StudyPlan make_study_plan(const StudyOptions& options);

}  // namespace mushy::batch
