#pragma once
// Save / restore of a service's state inside an increment (implicit coupling's redo), keyed by
// the client's tag: the part of SaveState / RestoreState that is the same for every service.
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "mushy/v1/mushy.pb.h"
#include "proto/wire/errors.h"

namespace mushy::wire {

template <class State>
class Checkpoints {
 public:
  // Stores (or replaces) the state under `tag`; returns the StateAck reply.
  v1::Envelope save(const std::string& tag, State state, std::uint32_t increment) {
    saved_[tag] = {std::move(state), increment};
    return ack(tag, increment);
  }
  // The state saved under `tag`; ServiceError UNKNOWN_STATE if there is none.
  const State& find(const std::string& tag) const { return entry(tag).state; }
  std::uint32_t increment(const std::string& tag) const { return entry(tag).increment; }
  static v1::Envelope ack(const std::string& tag, std::uint32_t increment) {
    v1::Envelope reply;
    reply.mutable_state_ack()->set_tag(tag);
    reply.mutable_state_ack()->set_increment(increment);
    return reply;
  }

 private:
  struct Entry {
    State state;
    std::uint32_t increment = 0;
  };
  const Entry& entry(const std::string& tag) const {
    const auto it = saved_.find(tag);
    if (it == saved_.end())
      throw ServiceError(v1::ERROR_CODE_UNKNOWN_STATE, "no saved state '" + tag + "'");
    return it->second;
  }
  std::map<std::string, Entry> saved_;
};

}  // namespace mushy::wire
