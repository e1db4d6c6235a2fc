#include "orchestrator/scheme/stroke_services.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "proto/wire/errors.h"

namespace mushy::orchestrator {
namespace {

enum class Checkpoint { kSave, kRestore };

// SaveState / RestoreState under `tag` (and with `file`, a name in the service's state
// folder, to or from that file).
void state_request(ServiceHandle& s, Checkpoint what, const std::string& tag,
                   const std::string& file = "") {
  v1::Envelope req;
  if (what == Checkpoint::kSave) {
    req.mutable_save_state()->set_tag(tag);
    req.mutable_save_state()->set_file(file);
  } else {
    req.mutable_restore_state()->set_tag(tag);
    req.mutable_restore_state()->set_file(file);
  }
  s.client().request_expecting(req, v1::Envelope::kStateAck, wire::Idempotent::kYes);
}

}  // namespace

StrokeServices::StrokeServices(const RunSettings& settings, ProgressLine& progress)
    : settings_(settings), progress_(progress) {}

bool StrokeServices::wants_frame(std::uint32_t k) const {
  const auto n = settings_.increments;
  for (const double f : settings_.frames_at) {
    if (f <= 0.0) continue;  // the packed state is frame 0
    const auto kf = static_cast<std::uint32_t>(
        std::clamp<long>(std::lround(f / settings_.final_reduction * n), 1, n));
    if (kf == k) return true;
  }
  return false;
}

std::string StrokeServices::where() const {
  return increment_ > 0 ? "increment " + std::to_string(increment_) + " (" + stage_ + ")" : stage_;
}

v1::SetupReply StrokeServices::fem_setup(const v1::FemSetup& setup) {
  stage("fem_setup");
  v1::Envelope req;
  *req.mutable_fem_setup() = setup;
  v1::Envelope rep =
      fem_->client().request_expecting(req, v1::Envelope::kSetupReply, wire::Idempotent::kYes);
  return std::move(*rep.mutable_setup_reply());
}

v1::InterfaceState StrokeServices::fem_advance(std::uint32_t k,
                                               const std::vector<double>* pressure) {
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
  v1::Envelope rep = fem_->client().request_expecting(fem_req, v1::Envelope::kInterfaceState,
                                                      wire::Idempotent::kYes);
  return std::move(*rep.mutable_interface_state());
}

v1::DemReport StrokeServices::dem_advance(std::uint32_t k, const v1::InterfaceState& target) {
  stage("dem_advance");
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
  dem_time_ += seconds_since(t);
  transport_ += std::max(0.0, seconds_since(t) - rep.dem_report().timings().total());
  return std::move(*rep.mutable_dem_report());
}

void StrokeServices::save(const std::string& tag) {
  for (ServiceHandle* s : {fem_.get(), dem_.get()}) state_request(*s, Checkpoint::kSave, tag);
}

void StrokeServices::restore(const std::string& tag) {
  for (ServiceHandle* s : {fem_.get(), dem_.get()}) state_request(*s, Checkpoint::kRestore, tag);
}

void StrokeServices::restore_fem(const std::string& tag) {
  state_request(*fem_, Checkpoint::kRestore, tag);
}

void StrokeServices::save_dem_state(const std::string& tag, const std::string& file) {
  state_request(*dem_, Checkpoint::kSave, tag, file);
}

void StrokeServices::stop() {
  if (fem_) fem_->stop();
  if (dem_) dem_->stop();
}

}  // namespace mushy::orchestrator
