#include "orchestrator/batch/study_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "orchestrator/batch/batch_folder.h"
#include "orchestrator/batch/study_analysis.h"
#include "orchestrator/results/run_observables.h"
#include "orchestrator/results/study_file.h"
#include "orchestrator/results/study_plots.h"
#include "support/case.h"

namespace mushy::batch {
namespace {

namespace fs = std::filesystem;

// What fixes the runs' results besides their knob level and seed: the case and the --set.
std::string identity(const StudyOptions& o) {
  std::ostringstream s;
  s << "case " << fs::absolute(o.case_file).lexically_normal().string() << "\n";
  for (const auto& set : o.sets) s << "set " << set << "\n";
  return s.str();
}

}  // namespace

int run_study(const StudyCommand& command, std::ostream& out, std::ostream& err) {
  StudyPlan plan;
  try {
    plan = make_study_plan(command.study);
  } catch (const CaseError& e) {
    err << "mushy study: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "mushy study: " << e.what() << "\n";
    return 2;
  }
  if (command.dry_run) {
    out << "would run " << plan.jobs.size() << " runs into " << plan.out.string() << "/";
    if (plan.jobs.size() < plan.data.runs.size())
      out << " (" << plan.data.runs.size() - plan.jobs.size()
          << " settings are the same case as another knob's level and share its runs)";
    out << ":\n";
    for (const auto& j : plan.jobs) out << "  " << j.label << "  -> " << j.folder.string() << "\n";
    return 0;
  }
  try {
    if (!claim_folder(plan.out, "study.identity", identity(command.study), "study", err)) return 2;
  } catch (const std::exception& e) {
    err << "mushy study: " << plan.out.string() << ": " << e.what() << "\n";
    return 2;
  }

  PoolOptions pool;
  pool.jobs = command.jobs;
  pool.say = [&out](const std::string& line) { out << line << "\n" << std::flush; };
  out << "mushy study: " << plan.jobs.size() << " runs of " << plan.data.case_name << " into "
      << plan.out.string() << "/\n";
  std::vector<PoolResult> done;
  try {
    done = run_pool(plan.jobs, pool);
  } catch (const std::exception& e) {
    err << "mushy study: " << e.what() << "\n";
    return 1;
  }

  std::vector<std::optional<results::RunObservables>> observed(plan.data.runs.size());
  std::vector<bool> failed_job(plan.jobs.size(), false);
  for (std::size_t i = 0; i < plan.data.runs.size(); ++i) {
    auto& run = plan.data.runs[i];
    const std::size_t j = plan.run_job[i];
    run.status = done[j].status;
    run.cpu_time = done[j].cpu_time;
    run.wall_time = done[j].wall_time;
    run.resumed = done[j].resumed;
    if (run.status == "completed") try {
        observed[i] =
            results::read_run_observables(plan.jobs[j].folder / "results.h5", plan.data.reductions);
      } catch (const std::exception& e) {
        run.status = std::string("failed: its results cannot be read: ") + e.what();
      }
    if (run.status != "completed") failed_job[j] = true;
  }
  const auto failed =
      static_cast<std::size_t>(std::count(failed_job.begin(), failed_job.end(), true));
  try {
    analyse_study(plan.data, observed);
    results::write_study_h5(plan.data, plan.out / "study.h5");
    results::write_study_text(plan.data, plan.out / "study.txt");
  } catch (const std::exception& e) {
    err << "mushy study: writing the study: " << e.what() << "\n";
    return 1;
  }
  std::ifstream table(plan.out / "study.txt");
  out << table.rdbuf();
  out << "wrote " << (plan.out / "study.h5").string() << ", " << (plan.out / "study.txt").string();
  // The plots come last: without them the numbers are all there.
  try {
    for (const auto& png : results::write_study_plots(plan.data, plan.out))
      out << ", " << png.string();
    out << "\n";
  } catch (const std::exception& e) {
    out << "\n";
    err << "mushy study: no plots: " << e.what() << "\n";
  }
  if (failed > 0) {
    err << "mushy study: " << failed << " of " << plan.jobs.size()
        << " runs did not complete (study.txt lists them; the study is over the others)\n";
    return 1;
  }
  return 0;
}

}  // namespace mushy::batch
