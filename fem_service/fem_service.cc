#include "fem_service/fem_service.h"

#include <algorithm>

#include "proto/wire/errors.h"
#include "proto/wire/finite_fields.h"
#include "proto/wire/server.h"
#include "proto/wire/service_main.h"
#include "support/fault_injection.h"

namespace mushy::fem {

using wire::run_service;
using wire::ServiceError;
using wire::ServiceIdentity;

v1::Envelope FemService::handle(const v1::Envelope& request, wire::Progress& progress) {
  v1::Envelope reply;
  switch (request.payload_case()) {
    case v1::Envelope::kFemSetup: {
      if (set_up_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "fem_setup was already served");
      const auto& s = request.fem_setup();
      // The contract is an entry point too: every number finite before a backend reads it.
      if (const std::string bad = wire::first_non_finite(s, ""); !bad.empty())
        throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, "fem_setup: " + bad);
      if (!s.backend().empty() && s.backend() != backend_->name())
        throw ServiceError(v1::ERROR_CODE_INVALID_SETUP,
                           "the case asks for FEM backend '" + s.backend() +
                               "' but this service runs '" + backend_->name() + "'");
      try {
        *reply.mutable_setup_reply()->mutable_interface() = backend_->setup(s);
        for (const auto& [key, value] : backend_->parameters()) {
          auto* p = reply.mutable_setup_reply()->add_parameters();
          p->set_key(key);
          p->set_value(value);
        }
        magnet_height_ = s.geometry().magnet_height();
        set_magnet_reduction(*reply.mutable_setup_reply()->mutable_interface());
      } catch (const std::invalid_argument& e) {
        throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, e.what());
      }
      set_up_ = true;
      return reply;
    }
    case v1::Envelope::kFemAdvance: {
      if (!set_up_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "fem_advance before fem_setup");
      const auto& a = request.fem_advance();
      maybe_inject_fault("fem_advance", a.increment());
      if (const std::string bad = wire::first_non_finite(a, "fem_advance"); !bad.empty())
        throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, bad);
      if (a.increment() != increment_ + 1)
        throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                           "fem_advance for increment " + std::to_string(a.increment()) +
                               ", expected " + std::to_string(increment_ + 1));
      try {
        *reply.mutable_interface_state() = backend_->advance(a, progress);
        set_magnet_reduction(*reply.mutable_interface_state());
      } catch (const std::invalid_argument& e) {
        throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, e.what());
      } catch (const std::runtime_error& e) {
        throw ServiceError(v1::ERROR_CODE_NUMERICAL,
                           "increment " + std::to_string(a.increment()) + ": " + e.what());
      }
      increment_ = a.increment();
      return reply;
    }
    case v1::Envelope::kSaveState:
      if (!set_up_) throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, "save_state before fem_setup");
      return saved_.save(request.save_state().tag(), backend_->save(), increment_);
    case v1::Envelope::kRestoreState: {
      const std::string& tag = request.restore_state().tag();
      backend_->restore(*saved_.find(tag));
      increment_ = saved_.increment(tag);
      return saved_.ack(tag, increment_);
    }
    default:
      throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                         "fem_service does not serve this request; it serves fem_setup, "
                         "fem_advance, save_state, restore_state");
  }
}

void FemService::set_magnet_reduction(v1::InterfaceState& s) const {
  const int n = s.coords_size() / 2;
  if (n == 0 || !(magnet_height_ > 0.0)) return;
  double lo = s.coords(1), hi = s.coords(1);
  for (int k = 1; k < n; ++k)
    lo = std::min(lo, s.coords(2 * k + 1)), hi = std::max(hi, s.coords(2 * k + 1));
  s.set_magnet_reduction(1.0 - (hi - lo) / magnet_height_);
}

int run_fem_service(int argc, char** argv, std::unique_ptr<FemBackend> backend) {
  const ServiceIdentity identity{v1::ROLE_FEM, backend->name(), backend->capabilities(),
                                 "fem_service", ""};
  const std::string program = "fem_" + backend->name();
  FemService service(std::move(backend));
  // The FEM keeps its saved states in memory only: it takes no state folder.
  return run_service(argc, argv, program, identity, [&](const wire::ServiceArgs&) {
    return [&](const v1::Envelope& req, wire::Progress& progress) {
      return service.handle(req, progress);
    };
  });
}

}  // namespace mushy::fem
