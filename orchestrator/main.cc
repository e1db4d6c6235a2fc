// mushy: the orchestrator's command line.
//
//   mushy run CASE [--set section.key=value]...   run a case (starts only the services it needs)
//   mushy validate CASE [--set ...]               check a case and print what would run
//   mushy resume RESULTS_DIR                      continue a stopped run from its last checkpoint
//   mushy plot RESULTS_DIR [--movie]              redo the XDMF, plots and summary of a run
//   mushy view RESULTS_DIR [--png FILE]           write view.py, the run's ParaView view
//   mushy keys                                    every case key with its default and help
//   mushy study CASE --vary KEY=v1,v2 [--seeds N]  what each approximation knob costs in accuracy
//   mushy sweep SWEEP.toml [--seeds N] [--jobs N]  working conditions, thesis ch. 3
// study and sweep under mpirun or srun spread their runs over the ranks (docs/cluster.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>

#include "orchestrator/batch/mpi_ranks.h"
#include "orchestrator/batch/study_command.h"
#include "orchestrator/batch/sweep_command.h"
#include "orchestrator/results/results.h"
#include "orchestrator/results/resume_point.h"
#include "orchestrator/setup/case_setup.h"
#include "orchestrator/stroke_run.h"
#include "proto/wire/run_keys.h"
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

// What each run.fidelity preset would set, and its DEM steps against this run's: the step is
// safety x the critical one, which grows as sqrt(mass scaling) [2.9], so the steps go as
// 1 / (safety sqrt(mass scaling)). Measured errors: docs/accuracy.md.
std::string presets(const Case& c, const std::string& case_path, std::vector<std::string> sets) {
  if (c.string("run.mode") == "fem-only") return "";
  std::string p = "  run.fidelity presets (now " + c.string("run.fidelity") +
                  "; DEM steps against this run's; measured error: docs/accuracy.md):\n";
  auto cost = [](const Case& k) {
    return 1.0 / (k.number("time.safety") * std::sqrt(k.number("time.mass_scaling")));
  };
  for (const char* name : {"fast", "default", "accurate"}) {
    sets.push_back(std::string("run.fidelity=") + name);
    const Case preset = Case::load(case_path, sets);
    sets.pop_back();
    std::string knobs;
    for (const auto& v : *fidelity_preset(name))
      knobs += (knobs.empty() ? "" : ", ") + v.key + " = " + v.toml;
    char ratio[64];
    std::snprintf(ratio, sizeof ratio, "%.3g x the steps", cost(preset) / cost(c));
    p += "    " + std::string(name) + ": " + knobs + ": " +
         (c.has("time.time_step") ? std::string("time.time_step is set, the steps follow it")
                                  : std::string(ratio)) +
         "\n";
  }
  return p;
}

// Why `mushy resume DIR` has nothing to continue when DIR has no results.h5. A folder with no
// results.h5 is one a run made and stopped in before its set-up wrote the file: no checkpoint,
// and the case it ran is not stored anywhere, so the way on is `mushy run` again.
std::string no_results_message(const std::filesystem::path& dir,
                               const std::string& why =
                                   "it stopped before its set-up wrote "
                                   "results.h5") {
  if (!std::filesystem::is_directory(dir))
    return dir.string() +
           " is not a folder: give the folder of a run, <run.output_dir>/<run.name> "
           "(e.g. results/plane_strain_capsule)";
  std::string logs;
  for (const char* log : {"fem_service.log", "dem_service.log"})
    if (std::filesystem::exists(dir / log)) logs += (logs.empty() ? "" : ", ") + std::string(log);
  const std::string parent = dir.parent_path().empty() ? "." : dir.parent_path().string();
  return "the run in " + dir.string() + " never started: " + why +
         " (while starting or setting up its services" +
         (logs.empty() ? std::string() : "; see " + logs + " there") +
         "), so there is nothing to resume. Start it again with `mushy run <case file> --set "
         "run.output_dir=" +
         parent + " --set run.name=" + dir.filename().string() + "`";
}

// mushy resume: the case as the run stored it, the run's own directory, its last checkpoint.
int resume_run(const std::filesystem::path& dir, const std::vector<std::string>& sets) {
  std::optional<Case> loaded;
  orchestrator::RunSettings settings;
  orchestrator::ResumeFrom from;
  try {
    const auto h5 = dir / "results.h5";
    if (!std::filesystem::exists(h5)) throw std::runtime_error(no_results_message(dir));
    for (const auto& s : sets)
      if (!(s.starts_with("output.") || s.starts_with("transport.")))
        throw std::runtime_error("--set " + s +
                                 ": a resumed run may change only output.* and transport.* keys "
                                 "(the others would change the result it continues)");
    const orchestrator::CheckpointLog log(dir / "checkpoint.log");
    results::ResumePoint point;
    try {
      point = results::read_resume_point(h5);
    } catch (const std::exception& e) {
      // Killed while results.h5 was being made: no checkpoint either, so nothing was lost.
      if (!log.last())
        throw std::runtime_error(no_results_message(
            dir, std::string("its results.h5 is incomplete (") + e.what() + ")"));
      throw;
    }
    if (point.status == "completed") {
      // Stopped after its last increment, while writing the XDMF, plots or summary.
      const bool outputs = std::filesystem::exists(dir / "summary.txt") &&
                           std::filesystem::exists(dir / "results.xdmf");
      throw std::runtime_error(
          "the run in " + dir.string() + " has completed: nothing to resume" +
          (outputs ? std::string()
                   : "; its summary or XDMF is missing (it stopped while writing them): `mushy "
                     "plot " +
                         dir.string() + "` writes them"));
    }
    std::vector<std::string> overrides = point.info.overrides;
    overrides.insert(overrides.end(), sets.begin(), sets.end());
    // The run's folder is where it is now, not where it was made: validate that one.
    overrides.push_back("run.output_dir=" + (dir.parent_path().empty()
                                                 ? std::string(".")
                                                 : dir.parent_path().string()));
    loaded.emplace(
        Case::from_string(point.info.case_text, (dir / "case.toml").string(), overrides));
    settings = orchestrator::make_run_settings(*loaded);
    settings.output_dir = dir.parent_path().empty() ? "." : dir.parent_path();
    settings.name = dir.filename().string();
    const auto last = log.last();
    if (!last)
      throw std::runtime_error(no_results_message(
          dir,
          "it has no checkpoint (checkpoint.log is missing or empty: it stopped before its "
          "set-up finished, or its DEM could not save its state)"));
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

// mushy plot: the XDMF, plots and summary again; with --movie the animation too.
int plot_run(const std::filesystem::path& dir, bool movie, results::MovieOptions options,
             const std::string& size) {
  try {
    if (!size.empty()) results::parse_movie_size(size, options);
    for (const auto& x : results::write_xdmf(dir / "results.h5", dir / "results.xdmf"))
      std::cout << x.string() << "\n";
    for (const auto& png : results::write_plots(dir / "results.h5", dir))
      std::cout << png.string() << "\n";
    results::write_summary(dir / "results.h5", dir / "summary.txt");
    std::cout << (dir / "summary.txt").string() << "\n";
    if (movie) {
      const auto m = results::write_movie(dir / "results.h5", dir, options);
      std::printf("%s: %zu frames, %.2f s at %g frames/s, %dx%d (%s)\n", m.path.c_str(), m.frames,
                  m.duration, options.fps, options.width + options.width % 2,
                  options.height + options.height % 2, m.encoder.c_str());
    }
  } catch (const std::exception& e) {
    std::cerr << "mushy plot: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

std::string shell_quoted(const std::filesystem::path& p) {
  std::string s = "'";
  for (char c : p.string()) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

// mushy view: view.py beside the results; with --png, rendered headless by pvbatch.
int view_run(const std::filesystem::path& dir, const std::string& png, const std::string& time,
             const std::string& size) {
  std::filesystem::path script;
  try {
    if (!std::filesystem::exists(dir / "results.h5"))
      throw std::runtime_error((dir / "results.h5").string() +
                               " does not exist: give the directory of a run");
    script = results::write_view(dir);
  } catch (const std::exception& e) {
    std::cerr << "mushy view: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote " << script.string() << "\n";
  const bool pvbatch = !results::find_on_path("pvbatch").empty();
  if (!png.empty()) {
    if (!pvbatch) {
      std::cerr << "mushy view: --png needs ParaView's pvbatch (Debian: apt-get install "
                   "python3-paraview xvfb)\n";
      return 1;
    }
    std::string cmd =
        (results::find_on_path("xvfb-run").empty() ? ""
                                                   : "xvfb-run -a -s '-screen 0 1920x1080x24' ") +
        std::string("pvbatch ") + shell_quoted(script) + " --png " +
        shell_quoted(std::filesystem::absolute(png));
    if (!time.empty()) cmd += " --time " + shell_quoted(std::filesystem::path(time));
    if (!size.empty()) cmd += " --size " + shell_quoted(std::filesystem::path(size));
    if (std::system((cmd + " > /dev/null").c_str()) != 0 || !std::filesystem::exists(png)) {
      std::cerr << "mushy view: rendering failed: " << cmd << "\n";
      return 1;
    }
    std::cout << "wrote " << png << "\n";
    return 0;
  }
  if (!results::find_on_path("paraview").empty())
    std::cout << "open it:  paraview --script=" << shell_quoted(script) << "\n";
  else if (pvbatch)
    std::cout << "ParaView's GUI is not installed (Debian: apt-get install paraview); a picture "
                 "headless:  mushy view "
              << shell_quoted(dir) << " --png view.png\n";
  else
    std::cout << "ParaView is not installed (Debian: apt-get install paraview, or "
                 "python3-paraview xvfb to render headless); then:  paraview --script="
              << shell_quoted(script) << "\n";
  return 0;
}

}  // namespace

// `mushy keygen DIR`: one service's CURVE keys, for a service started by hand.
int keygen_files(const std::string& dir) {
  try {
    std::filesystem::create_directories(dir);
    const wire::RunKeys k = wire::RunKeys::generate();
    const std::filesystem::path service = std::filesystem::path(dir) / "service.keys";
    const std::filesystem::path client = std::filesystem::path(dir) / "client.keys";
    wire::write_key_file(service, k.service.text());
    wire::write_key_file(client, k.client.text());
    std::cout << "wrote " << service.string() << " (start the service with --keys "
              << service.string() << ") and " << client.string()
              << " (the case's fem.keys or dem.keys, with its endpoint)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mushy keygen: " << e.what() << "\n";
    return 2;
  }
}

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
  bool movie = false;
  results::MovieOptions movie_options;
  std::string size, png, view_time;
  plot->add_flag("--movie", movie,
                 "Also write movie.mp4 (ffmpeg) or movie.gif: the snapshots over the stroke");
  plot->add_option("--fps", movie_options.fps, "Movie frames per second (one per stored frame)")
      ->capture_default_str();
  plot->add_option("--size", size, "Movie size in pixels, WIDTHxHEIGHT (default 1280x720)");
  plot->add_option("--movie-format", movie_options.format,
                   "mp4, gif, or auto: mp4 when ffmpeg is installed, else gif")
      ->capture_default_str();
  auto* view = app.add_subcommand(
      "view", "Write view.py, the run's ParaView view (paraview --script=view.py)");
  view->add_option("results", results_dir, "A run's directory, holding results.h5")->required();
  view->add_option("--png", png, "Also render the view headless (pvbatch) into this PNG");
  view->add_option("--time", view_time,
                   "With --png: the reduction to show, a fraction (0.25); default the last frame");
  view->add_option("--size", size, "With --png: WIDTHxHEIGHT in pixels (default 1600x1000)");
  auto* keys = app.add_subcommand("keys", "List every case key with its default, range and help");
  std::string keygen_dir;
  auto* keygen = app.add_subcommand(
      "keygen", "Make the keys of a service started elsewhere: DIR/service.keys, DIR/client.keys");
  keygen->add_option("dir", keygen_dir, "A folder to write the two key files into (mode 600)")
      ->required();
  auto* resume = app.add_subcommand(
      "resume", "Continue a stopped run (killed, a service crashed) from its last checkpoint");
  resume->add_option("results", results_dir, "The run's directory, e.g. results/<run>")->required();
  resume->add_option("--set", sets,
                     "Override an output.* or transport.* key (they do not change the result)");

  batch::StudyCommand study_command;
  std::vector<std::string> varies;
  std::string study_out;
  auto* study = app.add_subcommand(
      "study",
      "Run a case over the levels of approximation knobs (and seeds) in parallel: "
      "the error of each against its cost, in <out>/study.h5, study.txt and plots");
  study->add_option("case", case_path, "Case file (TOML)")->required();
  study
      ->add_option("--vary", varies,
                   "KEY=v1,v2,...: a knob and its levels (repeatable; one knob varied at a "
                   "time; `mushy keys` marks the approximation knobs)")
      ->required();
  study
      ->add_option("--seeds", study_command.study.seeds,
                   "Runs per level, seeds 1..N (the seed spread tells noise from bias)")
      ->capture_default_str();
  study->add_option(
      "--jobs", study_command.jobs,
      "Runs at once (default: every core); under mpirun or srun, runs at once on each "
      "rank (default: the cores it is bound to)");
  study->add_option("--set", sets, "Override a case key in every run: section.key=value");
  study->add_option("--out", study_out,
                    "The study's folder (default <run.output_dir>/<run.name>_study); started "
                    "again there, it reruns only what did not finish");
  study->add_flag("--dry-run", study_command.dry_run, "List the runs, start none");

  batch::SweepCommand sweep_command;
  std::string sweep_file, sweep_out;
  auto* sweep = app.add_subcommand(
      "sweep",
      "Thesis ch. 3: run a case over working conditions (one factor at a time, or "
      "every combination) and choose the least crop loss C with cropped A >= a bound");
  sweep
      ->add_option("sweep", sweep_file,
                   "Sweep file (TOML), e.g. cases/chapter3/thesis_study.sweep.toml")
      ->required();
  sweep->add_option("--set", sets, "Override a case key in every run: section.key=value");
  sweep->add_option("--seeds", sweep_command.seeds, "Seeds per condition (default: the file's)");
  sweep->add_option(
      "--jobs", sweep_command.jobs,
      "Runs at once (default: every core); under mpirun or srun, runs at once on each "
      "rank (default: the cores it is bound to)");
  sweep->add_option("--out", sweep_out,
                    "The sweep's folder (default <run.output_dir>/<sweep file stem>_sweep); "
                    "started again there, it reruns only what did not finish");
  sweep->add_flag("--dry-run", sweep_command.dry_run, "List the runs, start none");

  CLI11_PARSE(app, argc, argv);

  auto batch_command = [&]() -> int {
    if (sweep->parsed()) {
      sweep_command.file = sweep_file;
      sweep_command.sets = sets;
      sweep_command.out = sweep_out;
      return batch::run_sweep(sweep_command, std::cout, std::cerr);
    }
    try {
      for (const auto& v : varies) study_command.study.vary.push_back(batch::parse_vary(v));
    } catch (const std::exception& e) {
      std::cerr << "mushy study: " << e.what() << "\n";
      return 2;
    }
    study_command.study.case_file = case_path;
    study_command.study.sets = sets;
    study_command.study.out = study_out;
    return batch::run_study(study_command, std::cout, std::cerr);
  };
  if (sweep->parsed() || study->parsed()) {
    if (!batch::mpi::launched()) return batch_command();
    // Under mpirun or srun (docs/cluster.md): rank 0 runs the command and spreads its runs over
    // the ranks; the others serve it until it is done.
    try {
      batch::mpi::init(argc, argv);
    } catch (const std::exception& e) {
      std::cerr << "mushy: " << e.what() << "\n";
      return 2;
    }
    if (batch::mpi::rank() > 0) return batch::mpi::serve();
    int code = 1;
    try {
      code = batch_command();
    } catch (const std::exception& e) {
      std::cerr << "mushy: " << e.what() << "\n";
      batch::mpi::abort_all(1);
    } catch (...) {
      batch::mpi::abort_all(1);
    }
    batch::mpi::finish();
    return code;
  }

  if (keys->parsed()) {
    std::cout << schema_help();
    return 0;
  }
  if (keygen->parsed()) return keygen_files(keygen_dir);
  if (plot->parsed()) return plot_run(results_dir, movie, movie_options, size);
  if (view->parsed()) return view_run(results_dir, png, view_time, size);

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
    std::cout << c.describe() << "\n" << plan(c, settings) << presets(c, case_path, sets);
    return 0;
  }
  orchestrator::StrokeRun one_way(c, settings);
  return one_way.run();
}
