#include "orchestrator/stroke_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <set>

#include "proto/wire/errors.h"

#ifndef MUSHY_SOFTWARE_VERSION
#define MUSHY_SOFTWARE_VERSION "unknown"
#endif

namespace mushy::orchestrator {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string percent(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * f);
  return b;
}

}  // namespace

StrokeRun::StrokeRun(const Case& c, RunSettings settings)
    : case_(c), settings_(std::move(settings)), progress_(settings_.progress) {
  dir_ = settings_.output_dir / settings_.name;
}

v1::DemReport StrokeRun::no_dem_report(const v1::InterfaceState& iface) {
  v1::DemReport r;
  // Every double of the report (top level) NaN, so the results read "not computed", not 0.
  const auto* d = r.GetDescriptor();
  const auto* refl = r.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* f = d->field(i);
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE && !f->is_repeated())
      refl->SetDouble(&r, f, std::nan(""));
  }
  r.set_increment(iface.increment());
  r.set_reduction(iface.reduction());
  r.set_time(iface.time());
  return r;
}

bool StrokeRun::wants_frame(std::uint32_t k) const {
  const auto n = settings_.increments;
  for (const double f : settings_.frames_at) {
    if (f <= 0.0) continue;  // the packed state is frame 0
    const auto kf = static_cast<std::uint32_t>(
        std::clamp<long>(std::lround(f / settings_.final_reduction * n), 1, n));
    if (kf == k) return true;
  }
  return false;
}

v1::InterfaceState StrokeRun::rigid_dies(std::uint32_t k) const {
  const double w = case_.quantity("geometry.magnet_width");
  const double h0 = case_.quantity("geometry.magnet_height");
  const double r = settings_.final_reduction * k / settings_.increments;
  v1::InterfaceState s;
  s.set_increment(k);
  s.set_reduction(r);
  s.set_time(r * h0 / case_.quantity("stroke.die_speed"));
  s.set_lower_die(0.0);
  s.set_upper_die(h0 * (1.0 - r));
  s.set_dimension_nodes(2);
  s.set_mesh_quality(1.0);
  if (k == 0)  // the outline the grains are packed in
    for (double v : {-w / 2, 0.0, w / 2, 0.0, w / 2, h0, -w / 2, h0}) s.add_coords(v);
  return s;
}

void StrokeRun::start_services() {
  const auto exe_dir = executable_dir();
  if (with_fem()) {
    const std::string backend = case_.string("fem.backend");
    stage_ = "starting fem_service";
    fem_ = std::make_unique<ServiceHandle>("fem_service", v1::ROLE_FEM, settings_.fem,
                                           (exe_dir / ("fem_" + backend)).string(),
                                           dir_ / "fem_service.log", settings_.transport);
    if (fem_->hello().backend() != backend)
      throw std::runtime_error("fem_service runs backend '" + fem_->hello().backend() +
                               "' but the case asks for fem.backend = '" + backend + "'");
    progress_.message("  " + fem_->describe());
  } else if (replay()) {
    stage_ = "reading the recorded interfaces";
    history_ = std::make_unique<results::InterfaceHistory>(settings_.replay_from);
    if (history_->increments() != settings_.increments)
      throw std::invalid_argument("run.replay_from has " + std::to_string(history_->increments()) +
                                  " increments but stroke.increments = " +
                                  std::to_string(settings_.increments) + ": they must agree");
    progress_.message("  no FEM (run.mode = replay): the interfaces of " +
                      settings_.replay_from.string() + " (status " + history_->run_status() + ")");
  } else {
    progress_.message("  no FEM (run.mode = none): a billet between flat dies");
  }
  if (with_dem()) {
    stage_ = "starting dem_service";
    dem_ = std::make_unique<ServiceHandle>("dem_service", v1::ROLE_DEM, settings_.dem,
                                           (exe_dir / "dem_service").string(),
                                           dir_ / "dem_service.log", settings_.transport);
    progress_.message("  " + dem_->describe());
  } else {
    progress_.message("  no DEM (run.mode = fem-only): the capsule FEM alone");
  }

  results::RunInfo info;
  info.run_name = settings_.name;
  info.mode = case_.string("run.mode");
  info.fem_backend = fem_ ? fem_->hello().backend() : replay() ? "replay" : "none";
  info.dem_backend = dem_ ? dem_->hello().backend() : "none";
  info.case_text = case_.text();
  info.resolved_case = case_.resolved_toml();
  info.overrides = case_.overrides();
  info.seed = settings_.seed;
  info.software_version = MUSHY_SOFTWARE_VERSION;
  writer_ = std::make_unique<results::ResultsWriter>(dir_ / "results.h5", info);
}

void StrokeRun::set_up() {
  v1::Envelope fem_reply;
  if (fem_) {
    stage_ = "fem_setup";
    v1::Envelope fem_req;
    *fem_req.mutable_fem_setup() = make_fem_setup(case_);
    fem_reply = fem_->client().request_expecting(fem_req, v1::Envelope::kSetupReply,
                                                 wire::Idempotent::kYes);
  } else if (history_) {
    *fem_reply.mutable_setup_reply()->mutable_interface() = history_->at(0);
  } else {
    // No capsule: the dies' starting positions stand for the interface at 0 %.
    v1::InterfaceState dies = rigid_dies(0);
    dies.clear_coords();
    *fem_reply.mutable_setup_reply()->mutable_interface() = dies;
  }

  if (!dem_) {
    writer_->write_setup(fem_reply.setup_reply(), v1::SetupReply{});
    set_up_ = true;
    return;
  }
  stage_ = "dem_setup (packing the grains)";
  v1::Envelope dem_req;
  *dem_req.mutable_dem_setup() = make_dem_setup(case_);
  *dem_req.mutable_dem_setup()->mutable_initial_interface() =
      (fem_ || history_) ? fem_reply.setup_reply().interface() : rigid_dies(0);
  const auto t0 = Clock::now();
  const v1::Envelope dem_reply = dem_->client().request_expecting(
      dem_req, v1::Envelope::kSetupReply, wire::Idempotent::kYes, [&](const v1::Heartbeat& h) {
        progress_.status("packing: " + h.activity() + " " + percent(h.progress()));
      });
  const auto& k = dem_reply.setup_reply().packing();
  char line[512];
  std::snprintf(line, sizeof line,
                "  packed %u grains (r = %.4g mm) in %llu steps, %.1f s: solid fraction %.1f %%, "
                "A = %.4f, max overlap %.3g r, residual force %.2g%s; dt = %.3g s (critical %.3g)",
                dem_req.dem_setup().grains().count(), 1e3 * k.grain_minor_semi_axis(),
                static_cast<unsigned long long>(k.steps()), since(t0), 100.0 * k.solid_fraction(),
                k.alignment(), k.max_overlap(), k.residual_force(),
                k.converged() ? "" : " (NOT converged: raise packing.max_steps)", k.time_step(),
                k.critical_time_step());
  progress_.message(line);
  writer_->write_setup(fem_reply.setup_reply(), dem_reply.setup_reply());
  set_up_ = true;
}

// One FEM increment. Touches only the FEM's client, so it may run on another thread while the
// DEM works (pipelined one-way); the caller orders the calls.
v1::Envelope StrokeRun::fem_advance(std::uint32_t k) {
  v1::Envelope fem_req;
  fem_req.mutable_fem_advance()->set_increment(k);
  fem_req.mutable_fem_advance()->set_want_mesh(wants_frame(k));
  return fem_->client().request_expecting(fem_req, v1::Envelope::kInterfaceState,
                                          wire::Idempotent::kYes);
}

void StrokeRun::stroke() {
  const std::uint32_t n = settings_.increments;
  // Pipelined one-way: FEM increment k+1 is solved while the DEM follows increment k. The DEM
  // sees the same interfaces in the same order, so its results are those of the sequential run.
  const bool pipeline = settings_.pipeline && fem_ && dem_;
  std::future<v1::Envelope> ahead;
  for (std::uint32_t k = 1; k <= n; ++k) {
    increment_ = k;
    const auto t0 = Clock::now();
    v1::Envelope iface;
    if (fem_) {
      stage_ = "fem_advance";
      iface = ahead.valid() ? ahead.get() : fem_advance(k);
      if (pipeline && k < n)
        ahead = std::async(std::launch::async, [this, k] { return fem_advance(k + 1); });
    } else if (history_) {
      *iface.mutable_interface_state() = history_->at(k);
    } else {
      *iface.mutable_interface_state() = rigid_dies(k);
    }
    const double fem_time = since(t0);
    if (!dem_) {
      results::IncrementTimes times;
      times.fem = times.total = fem_time;
      stage_ = "writing results";
      writer_->append_increment(iface.interface_state(), no_dem_report(iface.interface_state()),
                                times);
      total_wall_ += fem_time;
      progress_.increment(k, n, iface.interface_state().reduction(), std::nan(""), 0, 0.0);
      continue;
    }

    stage_ = "dem_advance";
    const auto t1 = Clock::now();
    v1::Envelope dem_req;
    auto* adv = dem_req.mutable_dem_advance();
    adv->set_increment(k);
    *adv->mutable_target() = iface.interface_state();
    adv->set_want_frame(wants_frame(k));
    const v1::Envelope rep = dem_->client().request_expecting(
        dem_req, v1::Envelope::kDemReport, wire::Idempotent::kYes, [&](const v1::Heartbeat& h) {
          char b[160];
          std::snprintf(b, sizeof b, "increment %u/%u: %s %.0f %%", k, n, h.activity().c_str(),
                        100.0 * h.progress());
          progress_.status(b);
        });
    const double dem_time = since(t1);
    const auto& report = rep.dem_report();

    results::IncrementTimes times;
    times.fem = fem_time;
    times.dem = dem_time;
    times.transport = std::max(0.0, dem_time - report.timings().total());
    times.total = since(t0);
    stage_ = "writing results";
    writer_->append_increment(iface.interface_state(), report, times);
    if (report.has_frame())
      writer_->write_frame(report.frame(), iface.interface_state(), report.reduction());
    transport_ += times.transport;
    dem_wall_ += times.dem;
    total_wall_ += times.total;
    progress_.increment(k, n, report.reduction(), report.alignment(), report.steps(), dem_time);
    if (report.contact_failures() > 0 && k == n)
      progress_.message("  note: " + std::to_string(report.contact_failures()) +
                        " contact evaluations in the last increment fell back to the robust "
                        "method (see /metrics/contact_failures)");
  }
}

void StrokeRun::finish(const std::string& status) {
  if (writer_) writer_->set_status(status);
  if (fem_) fem_->stop();
  if (dem_) dem_->stop();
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
  std::filesystem::create_directories(dir_);
  progress_.message("mushy: running " + case_.source() + " (mode " + case_.string("run.mode") +
                    ") into " + dir_.string());
  const auto t0 = Clock::now();
  try {
    start_services();
    set_up();
    stroke();
    progress_.finish();
    finish("completed");
  } catch (const std::exception& e) {
    progress_.finish();
    std::string where =
        increment_ > 0 ? "increment " + std::to_string(increment_) + " (" + stage_ + ")" : stage_;
    const std::string message = "run failed at " + where + ": " + e.what();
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
                since(t0), dem_wall_, transport_,
                total_wall_ > 0 ? 100.0 * transport_ / total_wall_ : 0.0, dir_.c_str());
  progress_.message(line);
  return 0;
}

}  // namespace mushy::orchestrator
