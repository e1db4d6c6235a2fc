#include "orchestrator/stroke_run.h"

#include <algorithm>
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

enum class Checkpoint { kSave, kRestore };

// SaveState / RestoreState under `tag` (and with `path`, to or from that file).
void state_request(ServiceHandle& s, Checkpoint what, const std::string& tag,
                   const std::string& path = "") {
  v1::Envelope req;
  if (what == Checkpoint::kSave) {
    req.mutable_save_state()->set_tag(tag);
    req.mutable_save_state()->set_path(path);
  } else {
    req.mutable_restore_state()->set_tag(tag);
    req.mutable_restore_state()->set_path(path);
  }
  s.client().request_expecting(req, v1::Envelope::kStateAck, wire::Idempotent::kYes);
}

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
      resume_(std::move(resume)),
      log_(dir_ / "checkpoint.log") {
  magnet_height_ = case_.quantity("geometry.magnet_height");
  if (two_way()) update_ = make_pressure_update(settings_.coupling);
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

  // Checkpoints need the DEM to write its state to a file; the liquid cells are not in it yet.
  const std::string liquid = case_.string("liquid.model");
  std::string no_checkpoint;
  if (dem_) {
    const auto& caps = dem_->hello().capabilities();
    if (std::find(caps.begin(), caps.end(), "state-file") == caps.end())
      no_checkpoint = "the DEM service cannot write its state to a file";
    else if (liquid == "cells" || liquid == "cells-volume")
      no_checkpoint = "the liquid cells are not part of the DEM's saved state yet";
  }
  checkpoints_ = no_checkpoint.empty();
  if (!checkpoints_)
    progress_.message("  note: no checkpoints (" + no_checkpoint +
                      "): `mushy resume` cannot continue this run");

  const auto h5 = dir_ / "results.h5";
  if (resume_) {
    const std::uint32_t kc = resume_->checkpoint.increment;
    stage_ = "reopening " + h5.string();
    if (fem_ && kc > 0) {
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

v1::Envelope StrokeRun::dem_setup_request(const v1::InterfaceState& fem_interface) const {
  v1::Envelope req;
  *req.mutable_dem_setup() = make_dem_setup(case_);
  // No capsule: the billet's outline at 0 % is what the grains are packed in.
  *req.mutable_dem_setup()->mutable_initial_interface() =
      (fem_ || history_) ? fem_interface : rigid_dies(0);
  return req;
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

  segments_ = static_cast<std::size_t>(fem_reply.setup_reply().interface().segments_size() / 2);
  if (two_way()) {
    // The first increment's pressure: the case's, else the FEM's own at set-up, else 0.
    const auto& i0 = fem_reply.setup_reply().interface();
    const double p0 = settings_.coupling.initial_pressure.value_or(
        i0.has_magnet_pressure() ? i0.magnet_pressure() : 0.0);
    pressure_.assign(settings_.coupling.per_segment ? segments_ : 1, p0);
    returned_ = pressure_;
  }
  if (resume_) {
    increment_ = resume_->checkpoint.increment;
    if (dem_) {
      stage_ = "dem_setup (from the checkpoint " + resume_->checkpoint.state_file.string() + ")";
      v1::Envelope dem_req = dem_setup_request(fem_reply.setup_reply().interface());
      dem_req.mutable_dem_setup()->set_state_file(resume_->checkpoint.state_file.string());
      const v1::Envelope rep = dem_->client().request_expecting(dem_req, v1::Envelope::kSetupReply,
                                                                wire::Idempotent::kYes);
      if (rep.setup_reply().interface().increment() != increment_)
        throw std::runtime_error("the DEM checkpoint " + resume_->checkpoint.state_file.string() +
                                 " is at increment " +
                                 std::to_string(rep.setup_reply().interface().increment()) +
                                 ", the checkpoint log says " + std::to_string(increment_));
    }
    if (fem_) fast_forward_fem();
    if (two_way() && !resume_->checkpoint.taken.empty()) {
      // What the next increment starts from: explicit the DEM's last answer, implicit the last
      // accepted pressure (the predictor).
      pressure_ = settings_.mode == CouplingMode::kTwoWayExplicit ? resume_->checkpoint.returned
                                                                  : resume_->checkpoint.taken;
      returned_ = resume_->checkpoint.returned;
    }
    char b[160];
    std::snprintf(b, sizeof b, " (the FEM re-advanced to it, largest node difference %.3g m)",
                  resume_worst_);
    progress_.message("  resumed after increment " + std::to_string(increment_) + " of " +
                      std::to_string(settings_.increments) + (fem_ ? b : ""));
    set_up_ = true;
    return;
  }

  if (!dem_) {
    writer_->write_setup(fem_reply.setup_reply(), v1::SetupReply{});
    set_up_ = true;
    checkpoint(0, nullptr);
    return;
  }
  stage_ = "dem_setup (packing the grains)";
  const v1::Envelope dem_req = dem_setup_request(fem_reply.setup_reply().interface());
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
  checkpoint(0, nullptr);
}

void StrokeRun::fast_forward_fem() {
  const std::uint32_t kc = resume_->checkpoint.increment;
  for (std::uint32_t k = 1; k <= kc; ++k) {
    increment_ = k;
    stage_ = "fem_advance (re-advancing the recorded increments)";
    progress_.status("resume: FEM increment " + std::to_string(k) + "/" + std::to_string(kc));
    const std::vector<double>* p =
        two_way() && k <= resume_->pressures.size() && !resume_->pressures[k - 1].empty()
            ? &resume_->pressures[k - 1]
            : nullptr;
    if (two_way() && !p)
      throw std::runtime_error("resume: results.h5 has no coupling pressure for increment " +
                               std::to_string(k));
    const v1::InterfaceState s = fem_advance(k, p).interface_state();
    const v1::InterfaceState& r = recorded_.at(k - 1);
    double worst = s.coords_size() == r.coords_size() ? 0.0 : INFINITY;
    for (int i = 0; i < s.coords_size() && i < r.coords_size(); ++i)
      worst = std::max(worst, std::abs(s.coords(i) - r.coords(i)));
    resume_worst_ = std::max(resume_worst_, worst);
    // The kinematic backend reproduces its increments exactly; the deal.II solver's
    // save/restore (implicit iterates) reproduces them to round-off.
    if (!(worst <= 1e-9 * magnet_height_))
      throw std::runtime_error(
          "resume: the FEM did not reproduce recorded increment " + std::to_string(k) +
          " (largest node difference " + std::to_string(worst) +
          " m): the backend, its build or its inputs changed since the run was started");
  }
}

// One FEM increment. Touches only the FEM's client, so it may run on another thread while the
// DEM works (pipelined one-way); the caller orders the calls.
v1::Envelope StrokeRun::fem_advance(std::uint32_t k, const std::vector<double>* pressure) {
  v1::Envelope fem_req;
  auto* a = fem_req.mutable_fem_advance();
  a->set_increment(k);
  a->set_want_mesh(wants_frame(k));
  if (pressure) {
    if (settings_.coupling.per_segment)
      *a->mutable_segment_pressure() = {pressure->begin(), pressure->end()};
    else
      a->set_prescribed_pressure(pressure->at(0));
  }
  return fem_->client().request_expecting(fem_req, v1::Envelope::kInterfaceState,
                                          wire::Idempotent::kYes);
}

v1::DemReport StrokeRun::dem_advance(std::uint32_t k, const v1::InterfaceState& target) {
  stage_ = "dem_advance";
  const std::uint32_t n = settings_.increments;
  v1::Envelope dem_req;
  auto* adv = dem_req.mutable_dem_advance();
  adv->set_increment(k);
  *adv->mutable_target() = target;
  adv->set_want_frame(wants_frame(k));
  const auto t = Clock::now();
  v1::Envelope rep = dem_->client().request_expecting(
      dem_req, v1::Envelope::kDemReport, wire::Idempotent::kYes, [&](const v1::Heartbeat& h) {
        char b[160];
        std::snprintf(b, sizeof b, "increment %u/%u: %s %.0f %%", k, n, h.activity().c_str(),
                      100.0 * h.progress());
        progress_.status(b);
      });
  dem_time_ += since(t);
  transport_ += std::max(0.0, since(t) - rep.dem_report().timings().total());
  return std::move(*rep.mutable_dem_report());
}

std::vector<double> StrokeRun::returned_pressure(const v1::DemReport& r) const {
  std::vector<double> y;
  if (settings_.coupling.per_segment) {
    if (static_cast<std::size_t>(r.segment_pressure_size()) != segments_)
      throw std::runtime_error("the DEM returned " + std::to_string(r.segment_pressure_size()) +
                               " segment pressures for an interface of " +
                               std::to_string(segments_) +
                               " segments (coupling.pressure = segments needs one per segment)");
    y.assign(r.segment_pressure().begin(), r.segment_pressure().end());
  } else {
    y.push_back(r.mean_interface_pressure());
  }
  for (double v : y)
    if (!std::isfinite(v))
      throw std::runtime_error("the DEM returned a pressure that is not finite");
  return y;
}

void StrokeRun::save_services(const std::string& tag) {
  for (ServiceHandle* s : {fem_.get(), dem_.get()}) state_request(*s, Checkpoint::kSave, tag);
}

void StrokeRun::restore_fem(const std::string& tag) {
  state_request(*fem_, Checkpoint::kRestore, tag);
}

void StrokeRun::restore_services(const std::string& tag) {
  for (ServiceHandle* s : {fem_.get(), dem_.get()}) state_request(*s, Checkpoint::kRestore, tag);
}

namespace {

// The size of the DEM's pressure: its net value is the difference of two large parts (the
// grains' contacts and the liquid's bulk response, each up to ~1 GPa in a fast stroke), and it
// is resolved only relative to them; a contact made or lost moves it by that much.
double pressure_size(const v1::DemReport& r, double scale) {
  return std::max({scale, std::abs(r.contact_pressure()), std::abs(r.liquid_pressure())});
}

// max_s |y − x| / max(max |y|, scale): the relative change the DEM asks for.
double pressure_residual(const std::vector<double>& x, const std::vector<double>& y, double scale) {
  double r = 0.0, m = scale;
  for (std::size_t i = 0; i < x.size(); ++i) {
    r = std::max(r, std::abs(y[i] - x[i]));
    m = std::max(m, std::abs(y[i]));
  }
  return r / m;
}

double largest_move(const v1::InterfaceState& a, const v1::InterfaceState& b) {
  double d = 0.0;
  for (int i = 0; i + 1 < a.coords_size() && i + 1 < b.coords_size(); i += 2)
    d = std::max(d, std::hypot(a.coords(i) - b.coords(i), a.coords(i + 1) - b.coords(i + 1)));
  return d;
}

std::string history_text(const results::CouplingRecord& r) {
  std::string s;
  char b[96];
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    std::snprintf(b, sizeof b, "%s%zu: %.3g / %.3g", i ? ", " : "", i + 1,
                  r.history[i].pressure_residual, r.history[i].displacement_change);
    s += b;
  }
  return s;
}

}  // namespace

results::CouplingRecord StrokeRun::explicit_increment(std::uint32_t k, v1::InterfaceState& iface,
                                                      v1::DemReport& report, double& fem_time) {
  stage_ = "fem_advance (two-way explicit)";
  const auto t = Clock::now();
  iface = fem_advance(k, &pressure_).interface_state();
  fem_time += since(t);
  report = dem_advance(k, iface);
  const std::vector<double> y = returned_pressure(report);
  results::CouplingRecord r;
  r.iterations = 1;
  r.pressure = pressure_;
  // Not iterated: the residual is the splitting error, what the next increment corrects.
  r.pressure_residual =
      pressure_residual(pressure_, y, pressure_size(report, settings_.coupling.pressure_scale));
  r.displacement_change = std::nan("");
  r.converged = true;
  r.history.push_back({r.pressure_residual, r.displacement_change});
  pressure_ = returned_ = y;
  return r;
}

results::CouplingRecord StrokeRun::implicit_increment(std::uint32_t k, v1::InterfaceState& iface,
                                                      v1::DemReport& report, double& fem_time) {
  const auto& cs = settings_.coupling;
  stage_ = "save_state (start of the increment)";
  save_services("start");
  update_->begin_increment();
  results::CouplingRecord r;
  std::vector<double> x = pressure_, y;
  if (cs.volume_held_predictor) {
    // The FEM's own volume-holding pressure: what a stiff liquid converges to.
    stage_ = "fem_advance (predictor: the volume held)";
    const auto t = Clock::now();
    const v1::InterfaceState held = fem_advance(k).interface_state();
    fem_time += since(t);
    if (held.has_magnet_pressure()) x.assign(x.size(), held.magnet_pressure());
    restore_fem("start");
  }
  // The FEM's compliance dV/dp by one probe below the first pressure (toward closing the cavity:
  // a rigid-plastic capsule runs away above its holding pressure, never below).
  double probe_dp = 0.0, probe_volume = 0.0;
  if (cs.compliance_first_step) {
    stage_ = "fem_advance (probing the capsule's compliance)";
    probe_dp = -1e-3 * std::max(std::abs(x[0]), cs.pressure_scale);
    std::vector<double> probe = x;
    for (double& v : probe) v += probe_dp;
    const auto t = Clock::now();
    probe_volume = fem_advance(k, &probe).interface_state().magnet_volume();
    fem_time += since(t);
    restore_fem("start");
  }
  std::optional<v1::InterfaceState> previous;
  for (std::uint32_t i = 1;; ++i) {
    if (i > 1) {
      stage_ = "restore_state (iterate " + std::to_string(i) + ")";
      restore_services("start");
    }
    stage_ = "fem_advance (iterate " + std::to_string(i) + ")";
    const auto t = Clock::now();
    iface = fem_advance(k, &x).interface_state();
    fem_time += since(t);
    report = dem_advance(k, iface);
    y = returned_pressure(report);
    const double res = pressure_residual(x, y, pressure_size(report, cs.pressure_scale));
    const double move = previous ? largest_move(*previous, iface) / magnet_height_ : std::nan("");
    r.history.push_back({res, move});
    r.iterations = i;
    r.pressure_residual = res;
    r.displacement_change = move;
    // Both measured: the first iterate has no earlier interface to compare with.
    r.converged = res <= cs.pressure_tolerance && previous && move <= cs.displacement_tolerance;
    r.pressure = x;
    if (r.converged || i >= cs.max_iterations) break;
    if (i == 1 && cs.compliance_first_step && report.has_liquid_volume()) {
      // y = p_c + K (1 − V_ℓ/V_ℓ0): dy/dV = −K/V_ℓ, so H' = −s with s = K/V_ℓ × dV/dp.
      const double dvdp = (iface.magnet_volume() - probe_volume) / -probe_dp;
      const double s = cs.liquid_bulk_modulus / report.liquid_volume() * dvdp;
      if (std::isfinite(s) && s > 0.0) update_->set_first_step(1.0 / (1.0 + s));
    }
    previous = iface;
    x = update_->next(x, y);
    for (double v : x)
      if (!std::isfinite(v))
        throw std::runtime_error("increment " + std::to_string(k) + ": the " + update_->name() +
                                 " update gave a pressure that is not finite after iterate " +
                                 std::to_string(i) + " (residuals " + history_text(r) + ")");
  }
  iterations_ += r.iterations;
  pressure_ = r.pressure;
  returned_ = y;
  if (!r.converged) {
    ++unconverged_;
    char b[256];
    std::snprintf(b, sizeof b,
                  "increment %u: the implicit coupling did not converge in %u iterates "
                  "(tolerances: pressure %.3g, displacement %.3g of the magnet height); "
                  "pressure / displacement residual per iterate: ",
                  k, r.iterations, cs.pressure_tolerance, cs.displacement_tolerance);
    const std::string what = b + history_text(r);
    if (cs.fail_on_no_convergence)
      throw std::runtime_error(what +
                               ". Raise coupling.max_iterations, lower coupling.relaxation, use "
                               "coupling.acceleration = aitken or iqn-ils, or set "
                               "coupling.on_no_convergence = continue");
    progress_.message("  note: " + what + " (accepted: coupling.on_no_convergence = continue)");
  }
  return r;
}

void StrokeRun::checkpoint(std::uint32_t k, const results::CouplingRecord* record) {
  if (!checkpoints_) return;
  CheckpointLog::Entry e;
  e.increment = k;
  if (dem_) {
    stage_ = "save_state (checkpoint)";
    // Two files in turn: the one the last complete log line names is never overwritten.
    e.state_file =
        std::filesystem::absolute(dir_ / ("dem_state_" + std::to_string(k % 2) + ".bin"));
    try {
      state_request(*dem_, Checkpoint::kSave, "checkpoint", e.state_file.string());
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
  if (record) {
    e.taken = record->pressure;
    e.returned = returned_;
  }
  log_.append(e);
}

void StrokeRun::stroke() {
  const std::uint32_t n = settings_.increments;
  const std::uint32_t first = resume_ ? resume_->checkpoint.increment + 1 : 1;
  // Pipelined one-way: FEM increment k+1 is solved while the DEM follows increment k. The DEM
  // sees the same interfaces in the same order, so its results are those of the sequential run.
  const bool pipeline = settings_.pipeline && fem_ && dem_ && !two_way();
  std::future<v1::Envelope> ahead;
  for (std::uint32_t k = first; k <= n; ++k) {
    increment_ = k;
    const auto t0 = Clock::now();
    const double dem0 = dem_time_, transport0 = transport_;
    v1::InterfaceState iface;
    v1::DemReport report;
    std::optional<results::CouplingRecord> record;
    double fem_time = 0.0;
    if (two_way()) {
      record = settings_.mode == CouplingMode::kTwoWayExplicit
                   ? explicit_increment(k, iface, report, fem_time)
                   : implicit_increment(k, iface, report, fem_time);
    } else {
      if (fem_) {
        stage_ = "fem_advance";
        iface = (ahead.valid() ? ahead.get() : fem_advance(k)).interface_state();
        if (pipeline && k < n)
          ahead = std::async(std::launch::async, [this, k] { return fem_advance(k + 1); });
      } else if (history_) {
        iface = history_->at(k);
      } else {
        iface = rigid_dies(k);
      }
      fem_time = since(t0);
      if (dem_) report = dem_advance(k, iface);
    }

    results::IncrementTimes times;
    times.fem = fem_time;
    times.total = since(t0);
    stage_ = "writing results";
    if (!dem_) {
      writer_->append_increment(iface, no_dem_report(iface), times);
      total_wall_ += times.total;
      progress_.increment(k, n, iface.reduction(), std::nan(""), 0, 0.0);
      checkpoint(k, nullptr);
      continue;
    }
    times.dem = dem_time_ - dem0;
    times.transport = transport_ - transport0;
    writer_->append_increment(iface, report, times, record ? &*record : nullptr);
    if (report.has_frame()) writer_->write_frame(report.frame(), iface, report.reduction());
    checkpoint(k, record ? &*record : nullptr);
    dem_wall_ += times.dem;
    total_wall_ += times.total;
    progress_.increment(k, n, report.reduction(), report.alignment(), report.steps(), times.dem);
    if (report.contact_failures() > 0 && k == n)
      progress_.message("  note: " + std::to_string(report.contact_failures()) +
                        " contact evaluations in the last increment fell back to the robust "
                        "method (see /metrics/contact_failures)");
  }
  if (two_way() && settings_.mode == CouplingMode::kTwoWayImplicit) {
    char b[200];
    std::snprintf(b, sizeof b, "  coupling (%s): %u iterates over %u increments, %u not converged",
                  update_->name().c_str(), iterations_, n - first + 1, unconverged_);
    progress_.message(b);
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
