// The door of a keyed service: a ZAP handler (ZeroMQ RFC 27) that lets in only the run's
// client key, and a monitor of the listening socket that reports handshakes failed before ZAP
// is asked (a client without keys, a wrong server key). Refusals are logged on stderr: of each
// kind (wrong key, failed handshake) the first 20 and then every 1000th, so a flood (a client
// reconnects every 100 ms) cannot fill the log.
#pragma once

#include <cstdint>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "proto/wire/run_keys.h"

namespace mushy::wire {

class ConnectionGuard {
 public:
  // Binds the ZAP handler in `context` and starts monitoring `socket`, then makes `socket` a
  // CURVE server with keys.server_secret. Call before `socket` binds: a connection accepted
  // before the handler exists would not be authenticated.
  ConnectionGuard(zmq::context_t& context, zmq::socket_t& socket, const ServiceKeys& keys,
                  std::string label);
  ConnectionGuard(const ConnectionGuard&) = delete;
  ConnectionGuard& operator=(const ConnectionGuard&) = delete;

  // The two sockets to poll for ZMQ_POLLIN: the ZAP handler, then the monitor.
  void add_poll_items(std::vector<zmq::pollitem_t>& items);
  // Serves what add_poll_items' items (starting at `first`) report ready.
  void on_ready(const std::vector<zmq::pollitem_t>& items, std::size_t first);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t refused() const { return refused_; }

 private:
  void answer_zap();
  void read_monitor_event();
  enum Kind { kWrongKey, kFailedHandshake };
  void log_refusal(Kind kind, const std::string& why);

  std::string label_;
  std::string client_key_;  // 32 bytes
  zmq::socket_t zap_;
  zmq::socket_t monitor_;
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t refused_of_[2] = {0, 0};
};

}  // namespace mushy::wire
