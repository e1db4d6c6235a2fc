#include "orchestrator/stroke_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "proto/wire/errors.h"

#ifndef MUSHY_SOFTWARE_VERSION
#define MUSHY_SOFTWARE_VERSION "unknown"
#endif

namespace mushy::orchestrator {
namespace {

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * f);
  return b;
}

}  // namespace

StrokeRun::StrokeRun(const Case& c, RunSettings settings, std::optional<ResumeFrom> resume)
    : case_(c),
      settings_(std::move(settings)),
      dir_(settings_.output_dir / settings_.name),
      progress_(settings_.progress),
      services_(settings_, progress_),
      scheme_(make_coupling_scheme(case_, settings_)),
      resume_(std::move(resume)),
      log_(dir_ / "checkpoint.log"),
      watch_(inertial_limit(case_)) {}

void StrokeRun::start_services() {
  const auto exe_dir = executable_dir();
  if (scheme_->uses_fem()) {
    const std::string backend = case_.string("fem.backend");
    services_.stage("starting fem_service");
    services_.set_fem(std::make_unique<ServiceHandle>(
        "fem_service", v1::ROLE_FEM, settings_.fem, (exe_dir / ("fem_" + backend)).string(),
        dir_ / "fem_service.log", settings_.transport));
    if (services_.fem()->hello().backend() != backend)
      throw std::runtime_error("fem_service runs backend '" + services_.fem()->hello().backend() +
                               "' but the case asks for fem.backend = '" + backend + "'");
    progress_.message("  " + services_.fem()->describe());
  }
  scheme_->start(services_);
  if (scheme_->uses_dem()) {
    services_.stage("starting dem_service");
    services_.set_dem(std::make_unique<ServiceHandle>(
        "dem_service", v1::ROLE_DEM, settings_.dem, (exe_dir / "dem_service").string(),
        dir_ / "dem_service.log", settings_.transport, std::filesystem::absolute(dir_)));
    progress_.message("  " + services_.dem()->describe());
  }

  results::RunInfo info;
  info.run_name = settings_.name;
  info.mode = case_.string("run.mode");
  info.fem_backend = scheme_->fem_backend(services_);
  info.dem_backend = services_.dem() ? services_.dem()->hello().backend() : "none";
  info.case_text = case_.text();
  info.resolved_case = case_.resolved_toml();
  info.overrides = case_.overrides();
  info.seed = settings_.seed;
  info.software_version = MUSHY_SOFTWARE_VERSION;
  decide_checkpoints();

  const auto h5 = dir_ / "results.h5";
  if (resume_) {
    const std::uint32_t kc = resume_->checkpoint.increment;
    services_.stage("reopening " + h5.string());
    if (services_.fem() && kc > 0) {
      results::InterfaceHistory recorded(h5);
      for (std::uint32_t k = 1; k <= kc; ++k) recorded_.push_back(recorded.at(k));
    }
    writer_ = std::make_unique<results::ResultsWriter>(results::ResultsWriter::reopen(h5, kc));
    log_.truncate_after(kc);
  } else {
    std::filesystem::remove(log_.file());
    writer_ = std::make_unique<results::ResultsWriter>(h5, info);
  }
}

void StrokeRun::decide_checkpoints() {
  std::string no_checkpoint;
  if (const ServiceHandle* dem = services_.dem()) {
    const auto& caps = dem->hello().capabilities();
    if (std::find(caps.begin(), caps.end(), "state-file") == caps.end())
      no_checkpoint = "the DEM service cannot write its state to a file";
  }
  checkpoints_ = no_checkpoint.empty();
  if (!checkpoints_)
    progress_.message("  note: no checkpoints (" + no_checkpoint +
                      "): `mushy resume` cannot continue this run");
}

v1::Envelope StrokeRun::dem_setup_request(const v1::InterfaceState& fem_interface) const {
  v1::Envelope req;
  *req.mutable_dem_setup() = make_dem_setup(case_);
  *req.mutable_dem_setup()->mutable_initial_interface() = scheme_->packing_interface(fem_interface);
  return req;
}

void StrokeRun::set_up() {
  const v1::SetupReply fem_setup = scheme_->set_up(services_);
  if (resume_) {
    resume(fem_setup.interface());
  } else if (!services_.dem()) {
    writer_->write_setup(fem_setup, v1::SetupReply{});
  } else {
    pack_grains(fem_setup);
  }
  set_up_ = true;
  if (!resume_) checkpoint(0, nullptr);
}

// The name the DEM knows a checkpoint's state file by: relative to the run folder, its state
// folder. A log naming a file elsewhere is refused.
std::string StrokeRun::state_file_name(const std::filesystem::path& file) const {
  const std::filesystem::path rel =
      std::filesystem::absolute(file).lexically_normal().lexically_relative(
          std::filesystem::absolute(dir_).lexically_normal());
  if (rel.empty() || *rel.begin() == "..")
    throw std::runtime_error("the checkpoint's DEM state " + file.string() +
                             " is outside the run folder " + dir_.string() +
                             ": the DEM reads states from its run folder only");
  return rel.generic_string();
}

void StrokeRun::resume(const v1::InterfaceState& fem_interface) {
  const std::uint32_t kc = resume_->checkpoint.increment;
  services_.set_increment(kc);
  if (ServiceHandle* dem = services_.dem()) {
    services_.stage("dem_setup (from the checkpoint " + resume_->checkpoint.state_file.string() +
                    ")");
    v1::Envelope dem_req = dem_setup_request(fem_interface);
    dem_req.mutable_dem_setup()->set_state_file(state_file_name(resume_->checkpoint.state_file));
    const v1::Envelope rep =
        dem->client().request_expecting(dem_req, v1::Envelope::kSetupReply, wire::Idempotent::kYes);
    if (rep.setup_reply().interface().increment() != kc)
      throw std::runtime_error("the DEM checkpoint " + resume_->checkpoint.state_file.string() +
                               " is at increment " +
                               std::to_string(rep.setup_reply().interface().increment()) +
                               ", the checkpoint log says " + std::to_string(kc));
  }
  const std::string note = scheme_->resume(services_, *resume_, recorded_);
  progress_.message("  resumed after increment " + std::to_string(kc) + " of " +
                    std::to_string(settings_.increments) + note);
}

void StrokeRun::pack_grains(const v1::SetupReply& fem_setup) {
  services_.stage("dem_setup (packing the grains)");
  const v1::Envelope dem_req = dem_setup_request(fem_setup.interface());
  const auto t0 = Clock::now();
  const v1::Envelope dem_reply = services_.dem()->client().request_expecting(
      dem_req, v1::Envelope::kSetupReply, wire::Idempotent::kYes, [&](const v1::Heartbeat& h) {
        progress_.status("packing: " + h.activity() + " " + percent(h.progress()));
      });
  const auto& k = dem_reply.setup_reply().packing();
  char line[512];
  std::snprintf(line, sizeof line,
                "  packed %u grains (r = %.4g mm) in %llu steps, %.1f s: solid fraction %.1f %%, "
                "A = %.4f, max overlap %.3g r, residual force %.2g%s; dt = %.3g s (critical %.3g)",
                dem_req.dem_setup().grains().count(), 1e3 * k.grain_minor_semi_axis(),
                static_cast<unsigned long long>(k.steps()), seconds_since(t0),
                100.0 * k.solid_fraction(), k.alignment(), k.max_overlap(), k.residual_force(),
                k.converged() ? "" : " (NOT converged: raise packing.max_steps)", k.time_step(),
                k.critical_time_step());
  progress_.message(line);
  writer_->write_setup(fem_setup, dem_reply.setup_reply());
}

void StrokeRun::checkpoint(std::uint32_t k, const Increment* increment) {
  if (!checkpoints_) return;
  CheckpointLog::Entry e;
  e.increment = k;
  if (services_.dem()) {
    services_.stage("save_state (checkpoint)");
    // Two files in turn: the one the last complete log line names is never overwritten. The
    // DEM is told the name; its state folder is this run's folder.
    const std::string name = "dem_state_" + std::to_string(k % 2) + ".bin";
    e.state_file = std::filesystem::absolute(dir_ / name);
    try {
      services_.save_dem_state("checkpoint", name);
    } catch (const wire::RemoteError& err) {
      // A DEM on another machine cannot write into this run's folder: the run goes on, without
      // checkpoints, and says so (a dead service is not a RemoteError and still ends the run).
      checkpoints_ = false;
      progress_.message("  note: no more checkpoints (the DEM could not write " +
                        e.state_file.string() + ": " + err.remote_message() +
                        "): `mushy resume` can continue only from those already written");
      return;
    }
  }
  if (increment && increment->coupling) {
    e.taken = increment->coupling->pressure;
    e.returned = increment->returned;
  }
  log_.append(e);
}

// One loop for every mode: the scheme gives each increment, the run records it.
void StrokeRun::stroke() {
  const std::uint32_t n = settings_.increments;
  const std::uint32_t first = resume_ ? resume_->checkpoint.increment + 1 : 1;
  for (std::uint32_t k = first; k <= n; ++k) {
    services_.set_increment(k);
    const auto t0 = Clock::now();
    const double dem0 = services_.dem_time(), transport0 = services_.transport();
    const Increment inc = scheme_->advance(services_, k);
    const auto* record = inc.coupling ? &*inc.coupling : nullptr;
    results::IncrementTimes times;
    times.fem = inc.fem_time;
    times.total = seconds_since(t0);
    times.dem = services_.dem_time() - dem0;
    times.transport = services_.transport() - transport0;
    services_.stage("writing results");
    writer_->append_increment(inc.interface, inc.report, times, record);
    if (inc.report.has_frame())
      writer_->write_frame(inc.report.frame(), inc.interface, inc.report.reduction());
    checkpoint(k, &inc);
    dem_wall_ += times.dem;
    total_wall_ += times.total;
    const bool grains = scheme_->uses_dem();
    const double nan = std::nan("");
    progress_.increment(k, n, inc.report.reduction(), inc.report.alignment(), inc.report.steps(),
                        times.dem, grains ? inc.report.inertial_number() : nan,
                        grains ? inc.report.energy_ratio() : nan);
    // After the increment is recorded and checkpointed: an InertialExcess (on_inertial_excess =
    // error) ends the run like a numerical failure, with increment k on disk.
    if (grains) {
      services_.stage("quasi-static watch");
      if (const auto warning =
              watch_.observe(k, inc.report.inertial_number(), inc.report.energy_ratio()))
        progress_.warning(*warning);
    }
    if (inc.report.contact_failures() > 0 && k == n)
      progress_.message("  note: " + std::to_string(inc.report.contact_failures()) +
                        " contact evaluations in the last increment fell back to the robust "
                        "method (see /metrics/contact_failures)");
  }
  const std::string summary = scheme_->summary(n - first + 1);
  if (!summary.empty()) progress_.message(summary);
  const std::string quasi_static = watch_.summary();
  if (!quasi_static.empty()) progress_.message(quasi_static);
}

void StrokeRun::finish(const std::string& status) {
  if (writer_) writer_->set_status(status);
  scheme_->stop();
  services_.stop();
  writer_.reset();  // closes the file so it can be read back
  if (!set_up_) return;
  const auto h5 = dir_ / "results.h5";
  try {
    results::write_xdmf(h5, dir_ / "results.xdmf");
    if (settings_.plots) results::write_plots(h5, dir_);
    results::write_summary(h5, dir_ / "summary.txt");
  } catch (const std::exception& e) {
    progress_.message(std::string("mushy: could not write plots or summary: ") + e.what());
  }
}

int StrokeRun::run() {
  // Before anything starts: a folder that cannot be made (validate checks what it can without
  // making one; a file of the run's name in run.output_dir, a full disk, a race remain).
  std::error_code made;
  std::filesystem::create_directories(dir_, made);
  if (made || !std::filesystem::is_directory(dir_)) {
    std::fprintf(stderr,
                 "mushy: cannot make the run's folder %s (run.output_dir = '%s', run.name = "
                 "'%s'): %s; give run.output_dir a writable folder and run.name a name not taken "
                 "there by a file. Nothing was started.\n",
                 dir_.c_str(), settings_.output_dir.c_str(), settings_.name.c_str(),
                 made ? made.message().c_str() : "it exists and is not a folder");
    return 2;
  }
  progress_.message("mushy: " + std::string(resume_ ? "resuming " : "running ") + case_.source() +
                    " (mode " + case_.string("run.mode") + ") into " + dir_.string());
  if (resume_ && resume_->iqn_memory_lost)
    progress_.message(
        "  note: coupling.iqn_reuse > 0: the quasi-Newton memory of the increments "
        "before the checkpoint is not saved, so the continued run agrees with an "
        "uninterrupted one within the coupling tolerance, not bit for bit");
  const auto t0 = Clock::now();
  try {
    start_services();
    set_up();
    stroke();
    progress_.finish();
    finish("completed");
  } catch (const std::exception& e) {
    progress_.finish();
    const std::string message = "run failed at " + services_.where() + ": " + e.what();
    std::fprintf(stderr, "mushy: %s\n", message.c_str());
    finish("failed: " + message);
    if (set_up_)
      std::fprintf(stderr, "mushy: every finished increment is in %s\n",
                   (dir_ / "results.h5").c_str());
    return 1;
  }
  char line[256];
  std::snprintf(line, sizeof line,
                "mushy: done in %.1f s (DEM %.1f s, transport %.3f s = %.2f %% of the stroke); "
                "results in %s",
                seconds_since(t0), dem_wall_, services_.transport(),
                total_wall_ > 0 ? 100.0 * services_.transport() / total_wall_ : 0.0, dir_.c_str());
  progress_.message(line);
  return 0;
}

}  // namespace mushy::orchestrator
