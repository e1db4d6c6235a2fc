// `mushy study CASE --vary KEY=v1,v2 [--vary ...] [--seeds N] [--jobs N]`: the runs of the
// plan (study_plan.h) through the pool (run_pool.h), then study.h5, study.txt and the plots in
// the study's folder. A study started again over the same folder reruns only what did not
// finish; one started with another case or other --set there is refused.
#pragma once

#include <cstddef>
#include <iosfwd>

#include "orchestrator/batch/study_plan.h"

namespace mushy::batch {

struct StudyCommand {
  StudyOptions study;
  std::size_t jobs = 0;  // 0: every core
  bool dry_run = false;  // list the runs, start none
};

// 0: every run completed; 1: some failed (the study is still written over the others);
// 2: bad options or case (nothing started).
int run_study(const StudyCommand& command, std::ostream& out, std::ostream& err);

}  // namespace mushy::batch
