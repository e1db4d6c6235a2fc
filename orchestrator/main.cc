// mushy: the orchestrator's command line.
//
//   mushy run CASE [--set section.key=value]...   run a case (starts only the services it needs)
//   mushy validate CASE [--set ...]               check a case and print what would run
//   mushy resume RESULTS_DIR                      continue a stopped run from its last checkpoint
//   mushy plot RESULTS_DIR                        redo the XDMF, plots and summary of a run
//   mushy keys                                    every case key with its default and help
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "orchestrator/results/results.h"
#include "orchestrator/results/resume_point.h"
#include "orchestrator/setup/case_setup.h"
#include "orchestrator/stroke_run.h"
#include "support/case.h"
#include "support/case_schema.h"

namespace {

using namespace mushy;

std::string plan(const Case& c, const orchestrator::RunSettings& s) {
  std::string p = "would run: mode " + c.string("run.mode") + ", " + std::to_string(s.increments) +
                  " increments to " + std::to_string(100.0 * s.final_reduction).substr(0, 5) +
                  " % reduction\n";
  auto where = [](const orchestrator::ServiceLocation& l, const std::string& dflt) {
    if (l.endpoint) return "connect to " + *l.endpoint;
    return "start " + (l.executable ? *l.executable : dflt);
  };
  if (s.mode == orchestrator::CouplingMode::kFemOnly)
    p += "  dem_service: not started (run.mode = fem-only: the capsule FEM alone)\n";
  if (s.mode == orchestrator::CouplingMode::kNone)
    p += "  fem_service: not started (run.mode = none: a billet between flat dies)\n";
  else if (s.mode == orchestrator::CouplingMode::kReplay)
    p += "  fem_service: not started (run.mode = replay: the interfaces of " +
         s.replay_from.string() + ")\n";
  else
    p += "  fem_service: backend " + c.string("fem.backend") + ", " +
         where(s.fem,
               (orchestrator::executable_dir() / ("fem_" + c.string("fem.backend"))).string()) +
         "\n";
  if (s.mode != orchestrator::CouplingMode::kFemOnly)
    p += "  dem_service: " + c.string("grains.shape") + " grains, " +
         where(s.dem, (orchestrator::executable_dir() / "dem_service").string()) + "\n";
  if (orchestrator::is_two_way(s.mode)) {
    const auto& cp = s.coupling;
    p += "  coupling: " + c.string("run.mode") + ", pressure " + c.string("coupling.pressure");
    if (s.mode == orchestrator::CouplingMode::kTwoWayImplicit)
      p += ", " + cp.acceleration + " (relaxation " + std::to_string(cp.relaxation).substr(0, 5) +
           "), up to " + std::to_string(cp.max_iterations) + " iterates per increment, " +
           (cp.fail_on_no_convergence ? "failing" : "going on") + " when not converged";
    p += "\n";
  }
  p += "  results: " + (s.output_dir / s.name).string() + "/\n";
  return p;
}

// mushy resume: the case as the run stored it, the run's own directory, its last checkpoint.
int resume_run(const std::filesystem::path& dir, const std::vector<std::string>& sets) {
  std::optional<Case> loaded;
  orchestrator::RunSettings settings;
  orchestrator::ResumeFrom from;
  try {
    const auto h5 = dir / "results.h5";
    if (!std::filesystem::exists(h5))
      throw std::runtime_error(h5.string() + " does not exist: give the directory of a run");
    for (const auto& s : sets)
      if (!(s.starts_with("output.") || s.starts_with("transport.")))
        throw std::runtime_error("--set " + s +
                                 ": a resumed run may change only output.* and transport.* keys "
                                 "(the others would change the result it continues)");
    const results::ResumePoint point = results::read_resume_point(h5);
    if (point.status == "completed")
      throw std::runtime_error("the run in " + dir.string() + " has completed: nothing to resume");
    std::vector<std::string> overrides = point.info.overrides;
    overrides.insert(overrides.end(), sets.begin(), sets.end());
    loaded.emplace(
        Case::from_string(point.info.case_text, (dir / "case.toml").string(), overrides));
    settings = orchestrator::make_run_settings(*loaded);
    settings.output_dir = dir.parent_path().empty() ? "." : dir.parent_path();
    settings.name = dir.filename().string();
    const orchestrator::CheckpointLog log(dir / "checkpoint.log");
    const auto last = log.last();
    if (!last)
      throw std::runtime_error("no checkpoint in " + dir.string() +
                               " (checkpoint.log is missing or empty: the run stopped before "
                               "its setup finished, or its DEM could not save its state)");
    if (last->increment > point.completed)
      throw std::runtime_error("checkpoint.log is at increment " + std::to_string(last->increment) +
                               " but results.h5 ends at " + std::to_string(point.completed) +
                               ": they do not belong together");
    from.checkpoint = *last;
    from.pressures.assign(
        point.pressures.begin(),
        point.pressures.begin() + std::min<std::size_t>(point.pressures.size(), last->increment));
    from.iqn_memory_lost = settings.coupling.iqn_reuse > 0 &&
                           settings.coupling.acceleration == "iqn-ils" && last->increment > 0;
  } catch (const std::exception& e) {
    std::cerr << "mushy resume: " << e.what() << "\n";
    return 2;
  }
  orchestrator::StrokeRun run(*loaded, settings, from);
  return run.run();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "mushy: grain-by-grain simulation of mushy-state forming (FEM capsule + DEM grains)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("mushy ") + MUSHY_SOFTWARE_VERSION);

  std::string case_path, results_dir;
  std::vector<std::string> sets;
  auto* run = app.add_subcommand("run", "Run a case and write results/<name>/");
  run->add_option("case", case_path, "Case file (TOML), e.g. cases/plane_strain_capsule.toml")
      ->required();
  run->add_option("--set", sets, "Override a case key: section.key=value (repeatable)");
  auto* validate = app.add_subcommand("validate", "Check a case file and print what would run");
  validate->add_option("case", case_path, "Case file (TOML)")->required();
  validate->add_option("--set", sets, "Override a case key: section.key=value (repeatable)");
  auto* plot = app.add_subcommand("plot", "Rewrite the XDMF, PNG plots and summary of a run");
  plot->add_option("results", results_dir, "A run's directory, holding results.h5")->required();
  auto* keys = app.add_subcommand("keys", "List every case key with its default, range and help");
  auto* resume = app.add_subcommand(
      "resume", "Continue a stopped run (killed, a service crashed) from its last checkpoint");
  resume->add_option("results", results_dir, "The run's directory, e.g. results/<run>")->required();
  resume->add_option("--set", sets,
                     "Override an output.* or transport.* key (they do not change the result)");

  CLI11_PARSE(app, argc, argv);

  if (keys->parsed()) {
    std::cout << schema_help();
    return 0;
  }
  if (plot->parsed()) {
    try {
      const std::filesystem::path dir = results_dir;
      results::write_xdmf(dir / "results.h5", dir / "results.xdmf");
      for (const auto& png : results::write_plots(dir / "results.h5", dir))
        std::cout << png.string() << "\n";
      results::write_summary(dir / "results.h5", dir / "summary.txt");
      std::cout << (dir / "summary.txt").string() << "\n";
    } catch (const std::exception& e) {
      std::cerr << "mushy plot: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }

  if (resume->parsed()) return resume_run(results_dir, sets);

  std::optional<Case> loaded;
  orchestrator::RunSettings settings;
  try {
    loaded.emplace(Case::load(case_path, sets));
    settings = orchestrator::make_run_settings(*loaded);
    // Building the setup messages runs the cross-checks of the translation too.
    (void)orchestrator::make_fem_setup(*loaded);
    (void)orchestrator::make_dem_setup(*loaded);
  } catch (const CaseError& e) {
    std::cerr << "mushy: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mushy: " << case_path << ": " << e.what() << "\n";
    return 2;
  }

  const Case& c = *loaded;
  if (validate->parsed()) {
    std::cout << c.describe() << "\n" << plan(c, settings);
    return 0;
  }
  orchestrator::StrokeRun one_way(c, settings);
  return one_way.run();
}
