#include "dem_service/dem_service.h"

#include <filesystem>

#include "dem_service/common/numerical_error.h"
#include "dem_service/common/param_text.h"
#include "proto/wire/errors.h"
#include "proto/wire/finite_fields.h"
#include "support/fault_injection.h"

namespace mushy::dem {
namespace {

using wire::ServiceError;

ProgressFn progress_of(wire::Progress& progress) {
  return [&progress](const std::string& what, double f) { progress.set(what, f); };
}

// SetupReply.parameters: what the scene built, by key (the contract's echo).
void echo_parameters(const Scene& scene, v1::SetupReply& out) {
  for (const auto& [key, value] : scene.parameters()) {
    auto* p = out.add_parameters();
    p->set_key(key);
    p->set_value(value);
  }
  out.set_threads(scene.threads());
}

}  // namespace

v1::Envelope DemService::handle(const v1::Envelope& request, wire::Progress& progress) {
  switch (request.payload_case()) {
    case v1::Envelope::kDemSetup:
      return setup(request.dem_setup(), progress);
    case v1::Envelope::kDemAdvance:
      return advance(request.dem_advance(), progress);
    case v1::Envelope::kSaveState:
      return save_state(request.save_state());
    case v1::Envelope::kRestoreState:
      return restore_state(request.restore_state());
    default:
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                         "dem_service does not serve this request; it serves dem_setup, "
                         "dem_advance, save_state, restore_state");
  }
}

v1::Envelope DemService::setup(const v1::DemSetup& s, wire::Progress& progress) {
  if (scene_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "dem_setup was already served");
  // The contract is an entry point too: every number finite before any of it is used.
  if (const std::string bad = wire::first_non_finite(s, ""); !bad.empty())
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, "dem_setup: " + bad);
  max_overlap_ = s.time().max_overlap();
  v1::Envelope reply;
  auto* out = reply.mutable_setup_reply();
  try {
    std::unique_ptr<Scene> scene = make_scene(s);
    if (!s.state_file().empty()) {
      // Resumed: the grains, the walls, the clock and the interface come from the file.
      const auto file = states_.resolve(s.state_file(), "dem_setup.state_file");
      scene_ = std::move(scene);
      read_state_file(file.string());
      out->mutable_packing();  // present and empty: nothing was packed
      *out->mutable_frame() = scene_->frame();
      *out->mutable_interface() = interface_;
      echo_parameters(*scene_, *out);
      return reply;
    }
    *out = scene->pack(s, progress_of(progress));
    echo_parameters(*scene, *out);
    scene_ = std::move(scene);
  } catch (const std::invalid_argument& e) {
    scene_.reset();
    interface_.Clear();
    throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
  } catch (const NumericalError& e) {
    throw ServiceError(v1::ERROR_CODE_NUMERICAL, e.what());
  }
  interface_ = s.initial_interface();
  *out->mutable_interface() = interface_;
  return reply;
}

v1::Envelope DemService::advance(const v1::DemAdvance& a, wire::Progress& progress) {
  if (!scene_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "dem_advance before dem_setup");
  if (a.increment() != interface_.increment() + 1)
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       "dem_advance for increment " + std::to_string(a.increment()) +
                           ", expected " + std::to_string(interface_.increment() + 1));
  maybe_inject_fault("dem_advance", a.increment());
  // A target at inf once ran an increment of 0 steps; a coordinate at inf, a pressure of 0.
  if (const std::string bad = wire::first_non_finite(a, "dem_advance"); !bad.empty())
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, bad);
  const double duration = a.target().time() - interface_.time();
  if (!(duration > 0.0))
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       "dem_advance.target.time must be after the current time " +
                           message_text(interface_.time()) + " s (got a step of " +
                           message_text(duration) + " s)");
  v1::Envelope reply;
  try {
    *reply.mutable_dem_report() = scene_->advance(a.target(), duration, progress_of(progress));
  } catch (const NumericalError& e) {
    throw ServiceError(v1::ERROR_CODE_NUMERICAL,
                       "increment " + std::to_string(a.increment()) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
  }
  check_overlap(reply.dem_report());
  interface_ = a.target();
  if (a.want_frame()) *reply.mutable_dem_report()->mutable_frame() = scene_->frame();
  return reply;
}

// The engines check the overlap at every step; an increment whose grains end beyond the limit
// (0 steps taken, or a wall that moved past them) must not be reported as a good one.
void DemService::check_overlap(const v1::DemReport& r) const {
  if (!(r.max_overlap() > max_overlap_)) return;
  throw ServiceError(v1::ERROR_CODE_NUMERICAL,
                     "increment " + std::to_string(r.increment()) + ": the grains end with a " +
                         "max overlap of " + message_text(r.max_overlap()) +
                         " of the minor semi-axis after " + std::to_string(r.steps()) +
                         " DEM steps (limit time.max_overlap = " + message_text(max_overlap_) +
                         "): the walls moved into the grains faster than the steps resolved");
}

v1::Envelope DemService::save_state(const v1::SaveState& s) {
  if (!scene_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "save_state before dem_setup");
  try {
    // The file first: a failed write must not look like a saved state.
    if (!s.file().empty()) write_state_file(states_.resolve(s.file(), "save_state.file").string());
  } catch (const std::invalid_argument& e) {
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
  }
  scene_->save(s.tag());
  return saved_.save(s.tag(), interface_, interface_.increment());
}

v1::Envelope DemService::restore_state(const v1::RestoreState& s) {
  const std::string& tag = s.tag();
  if (!s.file().empty()) {
    const std::string path = states_.resolve(s.file(), "restore_state.file").string();
    if (!scene_)
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                         "restore_state from '" + s.file() +
                             "' before dem_setup: set up the run first, or resume it with "
                             "dem_setup.state_file");
    if (!std::filesystem::exists(path))
      throw ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no state file '" + s.file() + "'");
    try {
      read_state_file(path);
    } catch (const std::invalid_argument& e) {
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
    }
    scene_->save(tag);
    return saved_.save(tag, interface_, interface_.increment());
  }
  const v1::InterfaceState& saved = saved_.find(tag);  // UNKNOWN_STATE for a tag never saved
  scene_->restore(tag);
  interface_ = saved;
  return saved_.ack(tag, interface_.increment());
}

void DemService::write_state_file(const std::string& path) const {
  StateWriter w;
  scene_->write_state(w);
  w.begin_section("dem_service");
  w.put_string(interface_.SerializeAsString());
  w.end_section();
  w.write_file(path);
}

void DemService::read_state_file(const std::string& path) {
  const StateFile file = StateFile::read(path);
  StateReader r = file.section("dem_service");
  v1::InterfaceState interface;
  if (!interface.ParseFromString(r.get_string("interface")))
    r.fail("the interface is not a valid InterfaceState message");
  r.expect_end();
  scene_->read_state(file);  // leaves the scene as it was when it throws
  interface_ = std::move(interface);
}

}  // namespace mushy::dem
