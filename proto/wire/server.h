// The service side of the contract: a ZeroMQ ROUTER that answers one request at a time.
//
// Server owns the generic parts of the call order in mushy.proto, so a service's handler only
// sees its own requests (setup, advance, save/restore):
//   * every envelope's protocol_version is checked (mismatch -> Error VERSION_MISMATCH);
//   * Hello is answered from the ServiceIdentity (Error ROLE_MISMATCH if the client expects
//     another role); with require_hello, anything but Hello or Shutdown before it is refused;
//   * Shutdown is answered with ShutdownAck, then serve() returns; while a request runs, with
//     on_shutdown_while_busy set, it is acknowledged and the process ends (the request's
//     client gets an Error saying it was interrupted);
//   * a request whose sequence equals the last one served is answered from the cached reply,
//     never executed twice (that makes client retries safe); a retry is recognised by equal
//     bytes, so a new client that counts from 1 again is served, not answered from the cache;
//   * the handler runs on a worker thread while serve() sends Heartbeat envelopes (same
//     sequence, activity and fraction from Progress) every heartbeat interval;
//   * a handler's ServiceError becomes an Error with its code, any other exception an Error
//     INTERNAL with its what();
//   * with keys (ServerOptions::keys), only the client holding the run's client key can
//     connect (CURVE, with a ZAP handler that accepts that one public key); every refused
//     connection is logged on stderr, so a foreign client is never served at all.
// Replies carry protocol_version, the request's sequence and sender = the service's role.
#pragma once

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "proto/wire/progress.h"
#include "proto/wire/protocol.h"
#include "proto/wire/run_keys.h"

namespace mushy::wire {

// What the service says about itself in HelloReply.
struct ServiceIdentity {
  v1::Role role = v1::ROLE_UNSPECIFIED;
  std::string backend;                    // e.g. "kinematic"
  std::vector<std::string> capabilities;  // e.g. "plane-strain", "save-restore"
  std::string name;                       // e.g. "fem_service", used in messages
  std::string software_version;           // empty: the mushy project version
};

struct ServerOptions {
  std::chrono::milliseconds heartbeat_interval{500};
  // Inbound messages above this are dropped by ZeroMQ (ZMQ_MAXMSGSIZE); a reply above it is
  // replaced by an Error INTERNAL that says so.
  std::size_t max_message_bytes = kDefaultMaxMessageBytes;
  bool require_hello = true;
  // How long a last reply (ShutdownAck) may take to leave when the server is destroyed.
  std::chrono::milliseconds linger{2000};
  // CURVE security: the server's secret key and the one client key it accepts. Without them
  // the server is unauthenticated (anyone reaching the endpoint can command it).
  std::optional<ServiceKeys> keys;
  // Called after a Shutdown that came while a request was running has been acknowledged (and
  // the running request answered with an Error): it must end the process, within the linger
  // (run_service's does). Unset: such a Shutdown is refused as busy, like any other request.
  std::function<void()> on_shutdown_while_busy;
};

class Server {
 public:
  using Handler = std::function<v1::Envelope(const v1::Envelope& request, Progress& progress)>;

  // Binds at once (tcp://127.0.0.1:* picks a free port); throws WireError if it cannot.
  Server(std::string bind_endpoint, ServiceIdentity identity, ServerOptions options = {});
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // The resolved endpoint, e.g. "tcp://127.0.0.1:40123".
  std::string endpoint() const;
  // Prints "MUSHY_ENDPOINT <endpoint>" as one flushed line on stdout, for a parent process.
  void announce() const;
  const ServiceIdentity& identity() const;

  // Serves requests until Shutdown has been answered. Call from one thread only.
  void serve(Handler handler);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mushy::wire
