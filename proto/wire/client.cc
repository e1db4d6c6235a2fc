#include "proto/wire/client.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "proto/wire/errors.h"

namespace mushy::wire {

namespace {

using Clock = std::chrono::steady_clock;

std::string seconds(std::chrono::milliseconds ms) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buffer;
}

}  // namespace

struct Client::Impl {
  std::string service;
  std::string endpoint;
  ClientOptions options;
  uint64_t next_sequence;
  bool lost = false;
  zmq::context_t context{1};
  zmq::socket_t dealer{context, zmq::socket_type::dealer};

  // "'dem_advance' (sequence 12)"
  static std::string what_of(const std::string& kind, uint64_t sequence) {
    return "'" + kind + "' (sequence " + std::to_string(sequence) + ")";
  }
};

Client::Client(std::string service_name, std::string endpoint, ClientOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (options.liveness <= std::chrono::milliseconds::zero() ||
      options.poll_tick <= std::chrono::milliseconds::zero()) {
    throw WireError("client of " + service_name + ": liveness (" +
                    std::to_string(options.liveness.count()) + " ms) and poll tick (" +
                    std::to_string(options.poll_tick.count()) + " ms) must be positive");
  }
  if (options.max_message_bytes == 0) {
    throw WireError("client of " + service_name + ": max_message_bytes must be positive");
  }
  impl_->service = std::move(service_name);
  impl_->endpoint = std::move(endpoint);
  impl_->options = std::move(options);
  impl_->next_sequence = impl_->options.first_sequence;
  impl_->dealer.set(zmq::sockopt::linger, 0);
  // ZeroMQ drops a larger inbound message before it is read into memory (decode() would only
  // check it once whole); the connection is reset and the request looks unanswered.
  impl_->dealer.set(zmq::sockopt::maxmsgsize,
                    static_cast<int64_t>(std::min<std::size_t>(
                        impl_->options.max_message_bytes,
                        static_cast<std::size_t>(std::numeric_limits<int64_t>::max()))));
  if (const auto& k = impl_->options.keys) {
    // CURVE client: the service's public key, our pair (Z85 with its terminating NUL).
    const auto set_key = [&](int option, const std::string& key, const char* what) {
      (void)decode_key(key, what);
      if (zmq_setsockopt(impl_->dealer.handle(), option, key.c_str(), key.size() + 1) != 0)
        throw WireError("client of " + impl_->service + ": cannot take " + what + ": " +
                        zmq_strerror(zmq_errno()));
    };
    set_key(ZMQ_CURVE_SERVERKEY, k->server_public, "the server public key");
    set_key(ZMQ_CURVE_PUBLICKEY, k->client_public, "the client public key");
    set_key(ZMQ_CURVE_SECRETKEY, k->client_secret, "the client secret key");
  }
  try {
    impl_->dealer.connect(impl_->endpoint);
  } catch (const zmq::error_t& e) {
    throw WireError("cannot connect to " + impl_->service + " at '" + impl_->endpoint +
                    "': " + e.what());
  }
}

Client::~Client() = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

const std::string& Client::service_name() const {
  return impl_->service;
}
const std::string& Client::endpoint() const {
  return impl_->endpoint;
}
uint64_t Client::next_sequence() const {
  return impl_->next_sequence;
}
bool Client::lost() const {
  return impl_->lost;
}

v1::Envelope Client::request(v1::Envelope req, Idempotent idempotent,
                             const std::function<void(const v1::Heartbeat&)>& on_heartbeat) {
  Impl& c = *impl_;
  const uint64_t sequence = c.next_sequence++;
  const std::string kind = payload_name(req);
  const std::string what = Impl::what_of(kind, sequence);
  req.set_protocol_version(kProtocolVersion);
  req.set_sequence(sequence);
  req.set_sender(c.options.role);
  std::string bytes;
  try {
    bytes = encode(req, c.options.max_message_bytes);
  } catch (const ProtocolError& e) {
    throw ProtocolError("cannot send " + what + " to " + c.service + ": " + e.what());
  }

  const unsigned attempts_allowed = idempotent == Idempotent::kYes ? c.options.retries + 1 : 1;
  unsigned attempts = 1;
  c.dealer.send(zmq::buffer(bytes), zmq::send_flags::none);
  const Clock::time_point first_sent = Clock::now();
  Clock::time_point last_heard = first_sent;

  while (true) {
    std::vector<zmq::pollitem_t> items = {{static_cast<void*>(c.dealer), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, c.options.poll_tick);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
    }
    while (true) {
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(c.dealer, std::back_inserter(frames), zmq::recv_flags::dontwait))
        break;
      if (frames.empty()) continue;
      v1::Envelope reply;
      try {
        reply = decode(frames.back().to_string_view(), c.options.max_message_bytes);
      } catch (const ProtocolError& e) {
        throw ProtocolError(c.service + " sent a bad reply to " + what + ": " + e.what());
      }
      if (reply.sequence() != sequence) continue;  // stale: a reply to an abandoned request
      last_heard = Clock::now();
      if (reply.has_heartbeat()) {
        if (on_heartbeat) on_heartbeat(reply.heartbeat());
        continue;
      }
      if (reply.has_error()) {
        const auto& error = reply.error();
        throw RemoteError(error.code(), error.message(),
                          c.service + " refused " + what + ": " + error_code_name(error.code()) +
                              ": " + error.message());
      }
      if (reply.protocol_version() != kProtocolVersion) {
        throw ProtocolError(c.service + " answered " + what + " with protocol version " +
                            std::to_string(reply.protocol_version()) +
                            "; this client speaks protocol version " +
                            std::to_string(kProtocolVersion));
      }
      return reply;
    }
    if (c.options.peer_check) {
      if (auto reason = c.options.peer_check()) {
        c.lost = true;
        throw PeerLost(c.service + " " + *reason + " while serving " + what);
      }
    }
    const auto silence = Clock::now() - last_heard;
    if (silence >= c.options.liveness) {
      if (attempts < attempts_allowed) {
        ++attempts;
        c.dealer.send(zmq::buffer(bytes), zmq::send_flags::none);  // same sequence: cached there
        last_heard = Clock::now();
        continue;
      }
      // The time waited, over all attempts: what the user sat through.
      const auto waited =
          std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - first_sent);
      std::string message =
          c.service + " did not answer " + what + " for " + seconds(waited) + ": no heartbeat";
      if (attempts > 1)
        message +=
            " (" + std::to_string(attempts) + " attempts of " + seconds(c.options.liveness) + ")";
      message += "; endpoint " + c.endpoint + " (a reply above this client's limit of " +
                 std::to_string(c.options.max_message_bytes) +
                 " bytes is dropped unread and looks the same)";
      c.lost = true;
      throw PeerLost(message);
    }
  }
}

v1::Envelope Client::request_expecting(
    v1::Envelope req, v1::Envelope::PayloadCase expected, Idempotent idempotent,
    const std::function<void(const v1::Heartbeat&)>& on_heartbeat) {
  const std::string kind = payload_name(req);
  const uint64_t sequence = impl_->next_sequence;
  v1::Envelope reply = request(std::move(req), idempotent, on_heartbeat);
  if (reply.payload_case() != expected) {
    throw ProtocolError(impl_->service + " answered " + Impl::what_of(kind, sequence) + " with '" +
                        payload_name(reply) + "'; expected '" + payload_name(expected) + "'");
  }
  return reply;
}

v1::HelloReply Client::hello(v1::Role expected_role) {
  v1::Envelope req;
  req.mutable_hello()->set_role(impl_->options.role);
  req.mutable_hello()->set_expected_role(expected_role);
  const uint64_t sequence = impl_->next_sequence;
  v1::Envelope reply =
      request_expecting(std::move(req), v1::Envelope::kHelloReply, Idempotent::kYes);
  if (expected_role != v1::ROLE_UNSPECIFIED && reply.hello_reply().role() != expected_role) {
    throw ProtocolError(impl_->service + " answered 'hello' (sequence " + std::to_string(sequence) +
                        ") as " + role_name(reply.hello_reply().role()) + "; expected " +
                        role_name(expected_role));
  }
  return reply.hello_reply();
}

void Client::shutdown() {
  v1::Envelope req;
  req.mutable_shutdown();
  request_expecting(std::move(req), v1::Envelope::kShutdownAck, Idempotent::kYes);
}

}  // namespace mushy::wire
