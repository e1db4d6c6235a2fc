#include "proto/wire/connection_guard.h"

#include <zmq.h>

#include <atomic>
#include <cstring>
#include <iostream>
#include <zmq_addon.hpp>

#include "proto/wire/errors.h"

namespace mushy::wire {

namespace {

constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";  // fixed by RFC 27
constexpr int kHandshakeFailures = ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL |
                                   ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                                   ZMQ_EVENT_HANDSHAKE_FAILED_AUTH;

std::string next_monitor_address() {
  static std::atomic<unsigned long> count{0};
  return "inproc://mushy-wire-monitor-" + std::to_string(++count);
}

std::string frame_text(const zmq::message_t& m) {
  std::string s;
  for (const char c : m.to_string_view().substr(0, 80)) s += (c >= 0x20 && c < 0x7f) ? c : '?';
  return s;
}

}  // namespace

ConnectionGuard::ConnectionGuard(zmq::context_t& context, zmq::socket_t& socket,
                                 const ServiceKeys& keys, std::string label)
    : label_(std::move(label)),
      client_key_(decode_key(keys.client_public, "the client public key")),
      zap_(context, zmq::socket_type::rep),
      monitor_(context, zmq::socket_type::pair) {
  (void)decode_key(keys.server_secret, "the server secret key");
  zap_.set(zmq::sockopt::linger, 0);
  try {
    zap_.bind(kZapEndpoint);
  } catch (const zmq::error_t& e) {
    throw WireError(label_ + " cannot start its ZAP handler: " + e.what());
  }
  const std::string address = next_monitor_address();
  if (zmq_socket_monitor(socket.handle(), address.c_str(), kHandshakeFailures) != 0)
    throw WireError(label_ + " cannot monitor its socket: " + zmq_strerror(zmq_errno()));
  monitor_.set(zmq::sockopt::linger, 0);
  monitor_.connect(address);
  socket.set(zmq::sockopt::zap_domain, "mushy");
  socket.set(zmq::sockopt::curve_server, 1);
  if (zmq_setsockopt(socket.handle(), ZMQ_CURVE_SECRETKEY, keys.server_secret.c_str(),
                     keys.server_secret.size() + 1) != 0)
    throw WireError(label_ + " cannot take its secret key: " + zmq_strerror(zmq_errno()));
}

void ConnectionGuard::add_poll_items(std::vector<zmq::pollitem_t>& items) {
  items.push_back({static_cast<void*>(zap_), 0, ZMQ_POLLIN, 0});
  items.push_back({static_cast<void*>(monitor_), 0, ZMQ_POLLIN, 0});
}

void ConnectionGuard::on_ready(const std::vector<zmq::pollitem_t>& items, std::size_t first) {
  if (items[first].revents & ZMQ_POLLIN) answer_zap();
  if (items[first + 1].revents & ZMQ_POLLIN) read_monitor_event();
}

// RFC 27: version, request id, domain, address, identity, mechanism, credentials...
void ConnectionGuard::answer_zap() {
  std::vector<zmq::message_t> frames;
  if (!zmq::recv_multipart(zap_, std::back_inserter(frames), zmq::recv_flags::dontwait)) return;
  if (frames.size() < 6) return;  // not a ZAP request: nothing a REP socket can answer sanely
  const std::string address = frame_text(frames[3]);
  const std::string mechanism = frame_text(frames[5]);
  const bool ok = mechanism == "CURVE" && frames.size() == 7 &&
                  frames[6].to_string_view() == std::string_view(client_key_);
  std::string why;
  if (!ok) {
    why = mechanism != "CURVE" ? "it does not use CURVE (mechanism " + mechanism + ")"
                               : "its client key is not this run's";
    log_refusal(kWrongKey, "from " + address + ": " + why);
  } else {
    ++accepted_;
  }
  const std::string status = ok ? "200" : "400";
  const std::string text = ok ? "OK" : why;
  const std::vector<zmq::const_buffer> reply = {
      zmq::const_buffer("1.0", 3),
      zmq::const_buffer(frames[1].data(), frames[1].size()),
      zmq::const_buffer(status.data(), status.size()),
      zmq::const_buffer(text.data(), text.size()),
      zmq::const_buffer(),
      zmq::const_buffer()};
  zmq::send_multipart(zap_, reply);
}

void ConnectionGuard::read_monitor_event() {
  std::vector<zmq::message_t> frames;
  if (!zmq::recv_multipart(monitor_, std::back_inserter(frames), zmq::recv_flags::dontwait)) return;
  if (frames.size() < 2 || frames[0].size() < 6) return;
  std::uint16_t event = 0;
  std::uint32_t value = 0;
  std::memcpy(&event, frames[0].data(), sizeof event);
  std::memcpy(&value, static_cast<const char*>(frames[0].data()) + 2, sizeof value);
  if (event == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) return;  // logged by answer_zap
  char code[16];
  std::snprintf(code, sizeof code, "0x%x", static_cast<unsigned>(value));
  log_refusal(
      kFailedHandshake,
      "at " + frame_text(frames[1]) + ": the security handshake failed (" +
          (event == ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL ? std::string("protocol error ") + code
                                                        : std::string("no detail")) +
          "): a client without this run's keys");
}

void ConnectionGuard::log_refusal(Kind kind, const std::string& why) {
  ++refused_;
  const std::uint64_t n = ++refused_of_[kind];
  if (n <= 20 || n % 1000 == 0) {
    std::cerr << label_ << ": refused a connection " << why << " (" << refused_
              << " refused so far)" << (n == 20 ? "; further ones of this kind: every 1000th" : "")
              << std::endl;
  }
}

}  // namespace mushy::wire
