#include "proto/wire/server.h"

#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <iostream>
#include <optional>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "proto/wire/connection_guard.h"
#include "proto/wire/errors.h"
#include "proto/wire/worker.h"

namespace mushy::wire {

namespace {

using Clock = std::chrono::steady_clock;

// Payloads that only ever travel from a service to its client.
bool is_reply_kind(v1::Envelope::PayloadCase c) {
  switch (c) {
    case v1::Envelope::kHelloReply:
    case v1::Envelope::kSetupReply:
    case v1::Envelope::kInterfaceState:
    case v1::Envelope::kDemReport:
    case v1::Envelope::kStateAck:
    case v1::Envelope::kShutdownAck:
    case v1::Envelope::kHeartbeat:
    case v1::Envelope::kError:
      return true;
    default:
      return false;
  }
}

using Route = std::vector<std::string>;  // ROUTER envelope frames (peer identity first)

struct Served {
  uint64_t sequence;
  std::string request_bytes;
  std::string reply_bytes;
};

struct InProgress {
  uint64_t sequence;
  std::string request_bytes;
  std::string kind;
  Route route;
};

void poll_retrying(std::vector<zmq::pollitem_t>& items, std::chrono::milliseconds timeout) {
  while (true) {
    try {
      zmq::poll(items, timeout);
      return;
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
  }
}

}  // namespace

struct Server::Impl {
  ServiceIdentity identity;
  ServerOptions options;
  zmq::context_t context{1};
  zmq::socket_t router{context, zmq::socket_type::router};
  std::unique_ptr<ConnectionGuard> guard;  // with keys only
  std::string endpoint;
  Progress progress;
  std::optional<Served> last_served;
  bool hello_done = false;

  std::string service_label() const {
    return identity.name.empty() ? role_name(identity.role) + " service" : identity.name;
  }

  void send(const Route& route, const std::string& bytes) {
    for (const auto& frame : route) router.send(zmq::buffer(frame), zmq::send_flags::sndmore);
    router.send(zmq::buffer(bytes), zmq::send_flags::none);
  }

  // Stamps and encodes a reply; an oversize reply becomes an Error that says so.
  std::string stamp(v1::Envelope reply, uint64_t sequence) {
    reply.set_protocol_version(kProtocolVersion);
    reply.set_sequence(sequence);
    reply.set_sender(identity.role);
    try {
      return encode(reply, options.max_message_bytes);
    } catch (const ProtocolError& e) {
      v1::Envelope error =
          make_error(v1::ERROR_CODE_INTERNAL, std::string("the reply does not fit: ") + e.what());
      error.set_protocol_version(kProtocolVersion);
      error.set_sequence(sequence);
      error.set_sender(identity.role);
      return encode(error);
    }
  }

  void reply_and_cache(const Route& route, uint64_t sequence, std::string request_bytes,
                       v1::Envelope reply) {
    std::string bytes = stamp(std::move(reply), sequence);
    send(route, bytes);
    last_served = Served{sequence, std::move(request_bytes), std::move(bytes)};
  }

  // Errors about the envelope itself are not cached: the request was never served.
  void reply_uncached(const Route& route, uint64_t sequence, v1::ErrorCode code,
                      std::string message) {
    send(route, stamp(make_error(code, std::move(message)), sequence));
  }

  void send_heartbeat(const InProgress& job) {
    const Progress::Snapshot snapshot = progress.snapshot();
    v1::Envelope beat;
    beat.mutable_heartbeat()->set_activity(snapshot.activity);
    beat.mutable_heartbeat()->set_progress(snapshot.fraction);
    send(job.route, stamp(std::move(beat), job.sequence));
  }

  v1::Envelope hello_reply(const v1::Hello& hello) const {
    if (hello.expected_role() != v1::ROLE_UNSPECIFIED && hello.expected_role() != identity.role) {
      return make_error(v1::ERROR_CODE_ROLE_MISMATCH,
                        "this service is " + role_name(identity.role) + " (" + service_label() +
                            ", backend '" + identity.backend + "'), not the " +
                            role_name(hello.expected_role()) + " service the client expects");
    }
    v1::Envelope envelope;
    auto* reply = envelope.mutable_hello_reply();
    reply->set_role(identity.role);
    reply->set_backend(identity.backend);
    for (const auto& capability : identity.capabilities) reply->add_capabilities(capability);
    reply->set_software_version(identity.software_version.empty() ? MUSHY_SOFTWARE_VERSION
                                                                  : identity.software_version);
    reply->set_pid(static_cast<int64_t>(::getpid()));
    return envelope;
  }

  struct Serving;  // the state of one serve() call
};

// One call of serve(): the worker thread, and the request it is executing if any. on_message
// applies the rules listed in server.h to each request, one named step per rule.
struct Server::Impl::Serving {
  Serving(Impl& server, Handler handler)
      : s(server),
        done_address(next_done_address()),
        done(bind_done(s.context, done_address)),
        worker(s.context, done_address, std::move(handler), s.progress) {}

  Impl& s;
  std::string done_address;
  zmq::socket_t done;  // the worker says here that its reply is ready
  Worker worker;
  std::optional<InProgress> busy;
  Clock::time_point next_heartbeat{};

  static std::string next_done_address() {
    static std::atomic<unsigned long> serve_count{0};  // inproc names must be unique per bind
    return "inproc://mushy-wire-worker-" + std::to_string(++serve_count);
  }

  static zmq::socket_t bind_done(zmq::context_t& context, const std::string& address) {
    zmq::socket_t socket(context, zmq::socket_type::pair);
    socket.set(zmq::sockopt::linger, 0);
    socket.bind(address);
    return socket;
  }

  // Until the next heartbeat while busy, else for ever.
  std::chrono::milliseconds poll_timeout() const {
    if (!busy) return std::chrono::milliseconds{-1};
    return std::max(std::chrono::milliseconds::zero(),
                    std::chrono::ceil<std::chrono::milliseconds>(next_heartbeat - Clock::now()));
  }

  void on_reply_ready() {
    zmq::message_t note;
    (void)done.recv(note, zmq::recv_flags::none);
    if (busy) {
      s.reply_and_cache(busy->route, busy->sequence, std::move(busy->request_bytes),
                        worker.take_reply());
      busy.reset();
    }
  }

  // Handles every message waiting on the router; true when one was Shutdown (answered).
  bool drain_requests() {
    while (true) {
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(s.router, std::back_inserter(frames), zmq::recv_flags::dontwait))
        return false;
      if (on_message(frames)) return true;  // Shutdown answered; the worker is idle
    }
  }

  void heartbeat_if_due() {
    if (busy && Clock::now() >= next_heartbeat) {
      s.send_heartbeat(*busy);
      next_heartbeat = Clock::now() + s.options.heartbeat_interval;
    }
  }

  // Returns true when the request was Shutdown (answered).
  bool on_message(std::vector<zmq::message_t>& frames) {
    if (frames.size() < 2) return false;  // no routing frame: not from a DEALER / REQ
    Route route;
    for (std::size_t i = 0; i + 1 < frames.size(); ++i) route.push_back(frames[i].to_string());
    std::string bytes = frames.back().to_string();

    std::optional<v1::Envelope> request = decode_request(route, bytes);
    if (!request) return false;
    const uint64_t sequence = request->sequence();
    const std::string kind = payload_name(*request);
    if (refuse_other_version(route, *request, kind)) return false;
    if (busy && request->has_shutdown() && s.options.on_shutdown_while_busy) {
      interrupt_for_shutdown(route, sequence);
      return true;  // not reached: the callback ends the process
    }
    if (busy) {
      answer_while_busy(std::move(route), sequence, bytes, kind);
      return false;
    }
    if (answer_retry_from_cache(route, sequence, bytes)) return false;
    switch (answer_in_server(route, *request, bytes, kind)) {
      case Answer::kAnswered:
        return false;
      case Answer::kShutdown:
        return true;
      case Answer::kForHandler:
        break;
    }
    start_job(std::move(route), std::move(*request), std::move(bytes), kind);
    return false;
  }

  // nullopt after answering bytes that are no envelope.
  std::optional<v1::Envelope> decode_request(const Route& route, const std::string& bytes) {
    try {
      return decode(bytes, s.options.max_message_bytes);
    } catch (const ProtocolError& e) {
      s.reply_uncached(route, 0, v1::ERROR_CODE_BAD_REQUEST, e.what());
      return std::nullopt;
    }
  }

  bool refuse_other_version(const Route& route, const v1::Envelope& request,
                            const std::string& kind) {
    if (request.protocol_version() == kProtocolVersion) return false;
    s.reply_uncached(route, request.sequence(), v1::ERROR_CODE_VERSION_MISMATCH,
                     "'" + kind + "' uses protocol version " +
                         std::to_string(request.protocol_version()) + " but " + s.service_label() +
                         " speaks protocol version " + std::to_string(kProtocolVersion));
    return true;
  }

  // Shutdown while a request runs: acknowledged, the busy request answered with an Error that
  // says why, the socket closed (its linger sends both), then the owner's callback ends the
  // process: a handler cannot be stopped from outside, and a service told to shut down must.
  void interrupt_for_shutdown(const Route& route, uint64_t sequence) {
    v1::Envelope ack;
    ack.mutable_shutdown_ack();
    s.send(route, s.stamp(std::move(ack), sequence));
    s.send(busy->route,
           s.stamp(make_error(v1::ERROR_CODE_INTERNAL,
                              "'" + busy->kind + "' (sequence " + std::to_string(busy->sequence) +
                                  ") interrupted: the service was told to shut down"),
                   busy->sequence));
    std::cerr << s.service_label() << ": shutdown requested while serving '" << busy->kind
              << "': interrupted" << std::endl;
    s.router.close();
    s.options.on_shutdown_while_busy();
  }

  // A retry of the request being served gets a heartbeat; anything else is refused.
  void answer_while_busy(Route route, uint64_t sequence, const std::string& bytes,
                         const std::string& kind) {
    if (sequence == busy->sequence && bytes == busy->request_bytes) {
      busy->route = std::move(route);  // a retry: the client may have reconnected
      s.send_heartbeat(*busy);
    } else {
      s.reply_uncached(route, sequence, v1::ERROR_CODE_BAD_REQUEST,
                       s.service_label() + " is busy serving '" + busy->kind + "' (sequence " +
                           std::to_string(busy->sequence) + "); '" + kind + "' (sequence " +
                           std::to_string(sequence) + ") refused");
    }
  }

  // A retry resends the same bytes; the same sequence with other content is a new request
  // (a new client counting from 1 again), not a retry.
  bool answer_retry_from_cache(const Route& route, uint64_t sequence, const std::string& bytes) {
    if (s.last_served && s.last_served->sequence == sequence &&
        bytes == s.last_served->request_bytes) {
      s.send(route, s.last_served->reply_bytes);
      return true;
    }
    return false;
  }

  enum class Answer { kAnswered, kShutdown, kForHandler };

  // What the server answers itself: Hello, Shutdown, an empty envelope, a reply sent as a
  // request, and anything before the handshake. `bytes` is moved from once answered.
  Answer answer_in_server(const Route& route, const v1::Envelope& request, std::string& bytes,
                          const std::string& kind) {
    const uint64_t sequence = request.sequence();
    switch (request.payload_case()) {
      case v1::Envelope::kHello: {
        v1::Envelope reply = s.hello_reply(request.hello());
        if (reply.has_hello_reply()) s.hello_done = true;
        s.reply_and_cache(route, sequence, std::move(bytes), std::move(reply));
        return Answer::kAnswered;
      }
      case v1::Envelope::kShutdown: {
        v1::Envelope reply;
        reply.mutable_shutdown_ack();
        s.reply_and_cache(route, sequence, std::move(bytes), std::move(reply));
        return Answer::kShutdown;
      }
      case v1::Envelope::PAYLOAD_NOT_SET:
        s.reply_and_cache(route, sequence, std::move(bytes),
                          make_error(v1::ERROR_CODE_BAD_REQUEST, "the envelope has no payload"));
        return Answer::kAnswered;
      default:
        break;
    }
    if (is_reply_kind(request.payload_case())) {
      s.reply_and_cache(
          route, sequence, std::move(bytes),
          make_error(v1::ERROR_CODE_BAD_REQUEST, "'" + kind + "' is a reply, not a request"));
      return Answer::kAnswered;
    }
    if (s.options.require_hello && !s.hello_done) {
      s.reply_and_cache(route, sequence, std::move(bytes),
                        make_error(v1::ERROR_CODE_BAD_REQUEST,
                                   "expected 'hello' first (the handshake), got '" + kind + "'"));
      return Answer::kAnswered;
    }
    return Answer::kForHandler;
  }

  // Hands the request to the worker; heartbeats go out until its reply is ready.
  void start_job(Route route, v1::Envelope request, std::string bytes, const std::string& kind) {
    s.progress.reset();
    busy = InProgress{request.sequence(), std::move(bytes), kind, std::move(route)};
    worker.submit(std::move(request));
    next_heartbeat = Clock::now() + s.options.heartbeat_interval;
  }
};

Server::Server(std::string bind_endpoint, ServiceIdentity identity, ServerOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (options.heartbeat_interval <= std::chrono::milliseconds::zero()) {
    throw WireError("heartbeat interval must be positive, got " +
                    std::to_string(options.heartbeat_interval.count()) + " ms");
  }
  if (options.max_message_bytes == 0) throw WireError("max_message_bytes must be positive");
  impl_->identity = std::move(identity);
  impl_->options = options;
  auto& router = impl_->router;
  router.set(zmq::sockopt::linger, static_cast<int>(options.linger.count()));
  router.set(zmq::sockopt::maxmsgsize, static_cast<int64_t>(options.max_message_bytes));
  if (options.keys) {
    impl_->guard = std::make_unique<ConnectionGuard>(impl_->context, router, *options.keys,
                                                     impl_->service_label());
  }
  try {
    router.bind(bind_endpoint);
  } catch (const zmq::error_t& e) {
    throw WireError(impl_->service_label() + " cannot bind '" + bind_endpoint + "': " + e.what());
  }
  impl_->endpoint = router.get(zmq::sockopt::last_endpoint);
}

Server::~Server() = default;

std::string Server::endpoint() const {
  return impl_->endpoint;
}

const ServiceIdentity& Server::identity() const {
  return impl_->identity;
}

void Server::announce() const {
  std::cout << "MUSHY_ENDPOINT " << impl_->endpoint << std::endl;  // endl: flushed for the parent
}

void Server::serve(Handler handler) {
  Impl::Serving serving(*impl_, std::move(handler));
  while (true) {
    std::vector<zmq::pollitem_t> items = {
        {static_cast<void*>(impl_->router), 0, ZMQ_POLLIN, 0},
        {static_cast<void*>(serving.done), 0, ZMQ_POLLIN, 0},
    };
    if (impl_->guard) impl_->guard->add_poll_items(items);
    poll_retrying(items, serving.poll_timeout());
    if (impl_->guard) impl_->guard->on_ready(items, 2);
    if (items[1].revents & ZMQ_POLLIN) serving.on_reply_ready();
    if ((items[0].revents & ZMQ_POLLIN) && serving.drain_requests()) return;
    serving.heartbeat_if_due();
  }
}

}  // namespace mushy::wire
