#include "orchestrator/scheme/replay_scheme.h"

#include <stdexcept>

namespace mushy::orchestrator {

void ReplayScheme::start(StrokeServices& s) {
  s.stage("reading the recorded interfaces");
  history_ = std::make_unique<results::InterfaceHistory>(settings_.replay_from);
  if (history_->increments() != settings_.increments)
    throw std::invalid_argument("run.replay_from has " + std::to_string(history_->increments()) +
                                " increments but stroke.increments = " +
                                std::to_string(settings_.increments) + ": they must agree");
  s.note("  no FEM (run.mode = replay): the interfaces of " + settings_.replay_from.string() +
         " (status " + history_->run_status() + ")");
}

v1::SetupReply ReplayScheme::set_up(StrokeServices& /*s*/) {
  v1::SetupReply r;
  *r.mutable_interface() = history_->at(0);
  return r;
}

Increment ReplayScheme::advance(StrokeServices& s, std::uint32_t k) {
  const auto t0 = Clock::now();
  Increment inc;
  inc.interface = history_->at(k);
  inc.fem_time = seconds_since(t0);
  inc.report = s.dem_advance(k, inc.interface);
  return inc;
}

}  // namespace mushy::orchestrator
