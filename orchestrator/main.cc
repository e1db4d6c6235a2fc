// mushy: the orchestrator's command line.
//
//   mushy run CASE [--set section.key=value]...   run a case (starts only the services it needs)
//   mushy validate CASE [--set ...]               check a case and print what would run
//   mushy plot RESULTS_DIR                        redo the XDMF, plots and summary of a run
//   mushy keys                                    every case key with its default and help
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "orchestrator/results/results.h"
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
  p += "  results: " + (s.output_dir / s.name).string() + "/\n";
  return p;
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
