// The files of a study: study.h5 (every run's settings, seed, status, cost and observables;
// every level's means, seed spreads and errors; every knob's reference) and study.txt, the
// table a person reads. Layout: docs/accuracy.md, "study.h5".
#pragma once

#include <filesystem>

#include "orchestrator/results/study_data.h"

namespace mushy::results {

void write_study_h5(const StudyData& d, const std::filesystem::path& h5);
void write_study_text(const StudyData& d, const std::filesystem::path& txt);

}  // namespace mushy::results
