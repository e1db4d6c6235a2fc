// The orchestrator side of the contract: a ZeroMQ DEALER that sends one request at a time and
// waits for its reply, with heartbeats, retries of idempotent requests and dead-peer detection.
// Not thread-safe: one thread per Client.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "mushy/v1/mushy.pb.h"
#include "proto/wire/protocol.h"
#include "proto/wire/run_keys.h"

namespace mushy::wire {

// Whether a request may be resent after silence. The server's reply cache makes a resend of
// the same sequence safe, so this is the caller's choice about side effects of a lost service.
enum class Idempotent : bool { kNo = false, kYes = true };

struct ClientOptions {
  // Longest silence (no reply, no heartbeat) before the peer counts as lost.
  std::chrono::milliseconds liveness{10000};
  // How often the socket and peer_check are looked at while waiting.
  std::chrono::milliseconds poll_tick{100};
  // Resends of an idempotent request after silence, before PeerLost.
  unsigned retries = 2;
  // Outbound requests above this are refused with ProtocolError; inbound replies above it are
  // dropped by ZeroMQ (ZMQ_MAXMSGSIZE) before they are read and show as silence (PeerLost).
  // Keep it equal to the service's limit: a request above the service's limit is dropped by
  // ZeroMQ on the service side and only shows as silence too.
  std::size_t max_message_bytes = kDefaultMaxMessageBytes;
  // Returns a reason ("exited with status 3", "killed by signal 9") once the peer is known
  // dead; polled every tick. Typically ChildProcess::peer_check().
  std::function<std::optional<std::string>()> peer_check;
  // The sender role stamped on requests.
  v1::Role role = v1::ROLE_ORCHESTRATOR;
  // Sequence number of the first request.
  uint64_t first_sequence = 1;
  // CURVE keys for a keyed service (ServerOptions::keys). A keyed service refuses a client
  // without them, or with other ones, at the handshake: that shows here as silence (PeerLost).
  std::optional<ClientKeys> keys;
};

class Client {
 public:
  // service_name is used in messages ("dem_service"). Connecting is lazy: no error here if
  // nothing listens yet.
  Client(std::string service_name, std::string endpoint, ClientOptions options = {});
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  Client(Client&&) noexcept;
  Client& operator=(Client&&) noexcept;

  // Fills protocol_version, sequence (the next one) and sender; sends; waits for the reply of
  // that sequence. Heartbeats reset the silence timer and are passed to on_heartbeat; replies
  // of older sequences are dropped. Throws PeerLost (silence past liveness with no retries
  // left, or peer_check reported a reason; its message states the time waited over all
  // attempts), RemoteError (Error payload), ProtocolError.
  v1::Envelope request(v1::Envelope req, Idempotent idempotent,
                       const std::function<void(const v1::Heartbeat&)>& on_heartbeat = {});

  // request(), then ProtocolError unless the reply's payload is `expected`.
  v1::Envelope request_expecting(
      v1::Envelope req, v1::Envelope::PayloadCase expected, Idempotent idempotent,
      const std::function<void(const v1::Heartbeat&)>& on_heartbeat = {});

  // The handshake: Hello{role, expected_role}. Checks the reply's protocol version and role.
  v1::HelloReply hello(v1::Role expected_role);

  // Shutdown -> ShutdownAck (idempotent).
  void shutdown();

  const std::string& service_name() const;
  const std::string& endpoint() const;
  // The sequence the next request will carry.
  uint64_t next_sequence() const;
  // True once a request ended in PeerLost: asking that peer again (Shutdown) would only wait
  // out liveness once more.
  bool lost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mushy::wire
