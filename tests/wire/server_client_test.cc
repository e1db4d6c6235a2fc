#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "proto/wire/client.h"
#include "proto/wire/errors.h"
#include "proto/wire/protocol.h"
#include "proto/wire/server.h"

namespace mushy::wire {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ServiceIdentity fem_identity() {
  return {v1::ROLE_FEM, "kinematic", {"plane-strain", "save-restore"}, "fem_service", ""};
}

v1::Envelope fem_advance(uint32_t increment) {
  v1::Envelope envelope;
  envelope.mutable_fem_advance()->set_increment(increment);
  return envelope;
}

v1::Envelope interface_state(uint32_t increment) {
  v1::Envelope envelope;
  envelope.mutable_interface_state()->set_increment(increment);
  return envelope;
}

// A Server serving on a thread of the test; stopped by Shutdown unless a test did it.
class ServerThread {
 public:
  ServerThread(Server::Handler handler, ServerOptions options = {},
               ServiceIdentity identity = fem_identity())
      : server_("tcp://127.0.0.1:*", std::move(identity), options),
        thread_([this, handler = std::move(handler)] {
          try {
            server_.serve(handler);
          } catch (const std::exception& e) {
            ADD_FAILURE() << "serve() threw: " << e.what();
          }
          done_ = true;
        }) {}

  ~ServerThread() {
    if (!done_) {
      try {
        ClientOptions options;
        options.liveness = 5s;
        Client("fem_service", server_.endpoint(), options).shutdown();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "shutdown failed: " << e.what();
      }
    }
    if (thread_.joinable()) thread_.join();
  }

  std::string endpoint() const { return server_.endpoint(); }
  bool done() const { return done_; }
  void join() { thread_.join(); }

 private:
  Server server_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

ClientOptions quick(std::chrono::milliseconds liveness, unsigned retries) {
  ClientOptions options;
  options.liveness = liveness;
  options.poll_tick = 10ms;
  options.retries = retries;
  return options;
}

// A bare DEALER for sending hand-made envelopes (fixed sequences, wrong versions).
class RawDealer {
 public:
  explicit RawDealer(const std::string& endpoint) : socket_(context_, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
  }
  void send(const v1::Envelope& envelope) { socket_.send(zmq::buffer(encode(envelope))); }
  std::string receive_bytes() {
    socket_.set(zmq::sockopt::rcvtimeo, 5000);
    zmq::message_t message;
    if (!socket_.recv(message)) throw std::runtime_error("no reply within 5 s");
    return message.to_string();
  }
  v1::Envelope receive() { return decode(receive_bytes()); }
  // The next envelope that is not a heartbeat.
  v1::Envelope receive_reply() {
    while (true) {
      v1::Envelope envelope = receive();
      if (!envelope.has_heartbeat()) return envelope;
    }
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

v1::Envelope stamped(v1::Envelope envelope, uint64_t sequence,
                     uint32_t version = kProtocolVersion) {
  envelope.set_protocol_version(version);
  envelope.set_sequence(sequence);
  envelope.set_sender(v1::ROLE_ORCHESTRATOR);
  return envelope;
}

v1::Envelope hello_envelope(v1::Role expected) {
  v1::Envelope envelope;
  envelope.mutable_hello()->set_role(v1::ROLE_ORCHESTRATOR);
  envelope.mutable_hello()->set_expected_role(expected);
  return envelope;
}

Server::Handler echo_handler(std::atomic<int>& calls) {
  return [&calls](const v1::Envelope& request, Progress&) {
    ++calls;
    return interface_state(request.fem_advance().increment());
  };
}

TEST(WireServerClient, HelloReturnsTheIdentity) {
  std::atomic<int> calls{0};
  ServerThread server(echo_handler(calls));
  EXPECT_TRUE(contains(server.endpoint(), "tcp://127.0.0.1:"));
  EXPECT_FALSE(contains(server.endpoint(), "*"));
  Client client("fem_service", server.endpoint(), quick(2s, 0));
  const v1::HelloReply reply = client.hello(v1::ROLE_FEM);
  EXPECT_EQ(reply.role(), v1::ROLE_FEM);
  EXPECT_EQ(reply.backend(), "kinematic");
  ASSERT_EQ(reply.capabilities_size(), 2);
  EXPECT_EQ(reply.capabilities(1), "save-restore");
  EXPECT_EQ(reply.pid(), ::getpid());
  EXPECT_FALSE(reply.software_version().empty());
  const v1::Envelope state = client.request(fem_advance(4), Idempotent::kYes);
  EXPECT_EQ(state.interface_state().increment(), 4u);
  EXPECT_EQ(state.sender(), v1::ROLE_FEM);
  EXPECT_EQ(state.protocol_version(), kProtocolVersion);
  EXPECT_EQ(state.sequence(), 2u);
  EXPECT_EQ(calls, 1);
  client.shutdown();
  server.join();  // serve() returned after ShutdownAck
  EXPECT_TRUE(server.done());
}

TEST(WireServerClient, HelloRoleMismatchIsRefused) {
  std::atomic<int> calls{0};
  ServerThread server(echo_handler(calls));
  Client client("fem_service", server.endpoint(), quick(2s, 0));
  try {
    client.hello(v1::ROLE_DEM);
    FAIL() << "a FEM service accepted a client expecting DEM";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_ROLE_MISMATCH);
    EXPECT_TRUE(contains(e.remote_message(), "this service is FEM")) << e.what();
    EXPECT_TRUE(contains(e.remote_message(), "not the DEM service")) << e.what();
    EXPECT_TRUE(contains(e.what(), "fem_service refused 'hello' (sequence 1)")) << e.what();
  }
}

TEST(WireServerClient, RequestBeforeHelloIsRefused) {
  std::atomic<int> calls{0};
  ServerThread server(echo_handler(calls));
  Client client("fem_service", server.endpoint(), quick(2s, 0));
  try {
    client.request(fem_advance(1), Idempotent::kYes);
    FAIL() << "fem_advance before hello was served";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST);
    EXPECT_TRUE(contains(e.remote_message(), "expected 'hello' first")) << e.what();
  }
  EXPECT_EQ(calls, 0);
}

TEST(WireServerClient, VersionMismatchIsRefusedNamingBothVersions) {
  std::atomic<int> calls{0};
  ServerThread server(echo_handler(calls));
  RawDealer dealer(server.endpoint());
  dealer.send(stamped(hello_envelope(v1::ROLE_FEM), 5, kProtocolVersion + 1));
  const v1::Envelope reply = dealer.receive_reply();
  ASSERT_TRUE(reply.has_error()) << reply.DebugString();
  EXPECT_EQ(reply.error().code(), v1::ERROR_CODE_VERSION_MISMATCH);
  EXPECT_EQ(reply.sequence(), 5u);
  EXPECT_EQ(reply.protocol_version(), kProtocolVersion);
  const std::string& message = reply.error().message();
  EXPECT_TRUE(contains(message, "protocol version " + std::to_string(kProtocolVersion + 1)))
      << message;
  EXPECT_TRUE(contains(message, "speaks protocol version " + std::to_string(kProtocolVersion)))
      << message;
}

TEST(WireServerClient, RepeatedSequenceIsAnsweredFromTheCache) {
  std::atomic<int> calls{0};
  ServerThread server(echo_handler(calls));
  RawDealer dealer(server.endpoint());
  dealer.send(stamped(hello_envelope(v1::ROLE_FEM), 1));
  ASSERT_TRUE(dealer.receive_reply().has_hello_reply());

  dealer.send(stamped(fem_advance(7), 2));
  const std::string first = dealer.receive_bytes();
  dealer.send(stamped(fem_advance(7), 2));
  const std::string second = dealer.receive_bytes();
  EXPECT_EQ(first, second);
  EXPECT_EQ(decode(second).interface_state().increment(), 7u);
  EXPECT_EQ(calls, 1);

  // The same sequence with other content is not a retry (a new client counting from 1).
  dealer.send(stamped(fem_advance(8), 2));
  EXPECT_EQ(dealer.receive_reply().interface_state().increment(), 8u);
  EXPECT_EQ(calls, 2);

  dealer.send(stamped(fem_advance(9), 3));
  EXPECT_EQ(dealer.receive_reply().interface_state().increment(), 9u);
  EXPECT_EQ(calls, 3);
}

TEST(WireServerClient, RetryWhileBusyIsNotExecutedTwice) {
  std::atomic<int> calls{0};
  ServerOptions options;
  options.heartbeat_interval = 10s;  // no periodic heartbeats: the client must retry
  ServerThread server(
      [&calls](const v1::Envelope& request, Progress&) {
        ++calls;
        std::this_thread::sleep_for(700ms);
        return interface_state(request.fem_advance().increment());
      },
      options);
  Client client("fem_service", server.endpoint(), quick(200ms, 20));
  client.hello(v1::ROLE_FEM);
  int beats = 0;
  const v1::Envelope reply =
      client.request(fem_advance(2), Idempotent::kYes, [&](const v1::Heartbeat&) { ++beats; });
  EXPECT_EQ(reply.interface_state().increment(), 2u);
  EXPECT_EQ(calls, 1);
  EXPECT_GE(beats, 1);  // each retry of a request in progress is answered by a heartbeat
}

TEST(WireServerClient, HandlerLongerThanLivenessSucceedsThanksToHeartbeats) {
  std::atomic<int> calls{0};
  ServerOptions options;
  options.heartbeat_interval = 50ms;
  ServerThread server(
      [&calls](const v1::Envelope& request, Progress& progress) {
        ++calls;
        for (int i = 0; i < 10; ++i) {
          progress.set("solving", (i + 1) / 10.0);
          std::this_thread::sleep_for(100ms);
        }
        return interface_state(request.fem_advance().increment());
      },
      options);
  Client client("fem_service", server.endpoint(), quick(300ms, 0));
  client.hello(v1::ROLE_FEM);
  std::vector<v1::Heartbeat> beats;
  const v1::Envelope reply = client.request(fem_advance(1), Idempotent::kNo,
                                            [&](const v1::Heartbeat& h) { beats.push_back(h); });
  EXPECT_EQ(reply.interface_state().increment(), 1u);
  EXPECT_EQ(calls, 1);
  ASSERT_GE(beats.size(), 2u);
  EXPECT_EQ(beats.back().activity(), "solving");
  for (std::size_t i = 1; i < beats.size(); ++i) {
    EXPECT_GE(beats[i].progress(), beats[i - 1].progress());
    EXPECT_LE(beats[i].progress(), 1.0);
  }
}

// A ROUTER that receives but never answers.
class SilentRouter {
 public:
  SilentRouter() : socket_(context_, zmq::socket_type::router) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.bind("tcp://127.0.0.1:*");
  }
  std::string endpoint() const { return socket_.get(zmq::sockopt::last_endpoint); }
  std::vector<v1::Envelope> drain() {
    std::vector<v1::Envelope> received;
    std::vector<zmq::pollitem_t> items = {{static_cast<void*>(socket_), 0, ZMQ_POLLIN, 0}};
    while (zmq::poll(items, 200ms) > 0) {
      std::vector<zmq::message_t> frames;
      while (zmq::recv_multipart(socket_, std::back_inserter(frames), zmq::recv_flags::dontwait)) {
        received.push_back(decode(frames.back().to_string_view()));
        frames.clear();
      }
    }
    return received;
  }
  zmq::socket_t& socket() { return socket_; }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_;
};

TEST(WireServerClient, SilentServerGivesPeerLostAfterRetries) {
  SilentRouter router;
  Client client("fem_service", router.endpoint(), quick(200ms, 2));
  const auto start = Clock::now();
  try {
    client.request(fem_advance(1), Idempotent::kYes);
    FAIL() << "a silent server answered";
  } catch (const PeerLost& e) {
    const auto elapsed = Clock::now() - start;
    // Issue 17: the message said "for 0.2 s" (one liveness) after 0.6 s; it states the wait.
    const std::string head = "fem_service did not answer 'fem_advance' (sequence 1) for ";
    const std::string what = e.what();
    ASSERT_TRUE(contains(what, head)) << what;
    const double stated = std::stod(what.substr(what.find(head) + head.size()));
    EXPECT_NEAR(stated, std::chrono::duration<double>(elapsed).count(), 0.15) << what;
    EXPECT_TRUE(contains(what, "no heartbeat (3 attempts of 0.2 s)")) << what;
    // Three silences of 200 ms; the upper bound only guards against a hang.
    EXPECT_GE(elapsed, 600ms);
    EXPECT_LT(elapsed, 600ms + 5s);
  }
  const auto received = router.drain();
  ASSERT_EQ(received.size(), 3u);
  for (const auto& envelope : received) EXPECT_EQ(envelope.sequence(), 1u);

  // Not idempotent: one attempt only, and the next request gets a new sequence.
  EXPECT_THROW(client.request(fem_advance(2), Idempotent::kNo), PeerLost);
  const auto second = router.drain();
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].sequence(), 2u);
}

TEST(WireServerClient, StaleRepliesAreDropped) {
  SilentRouter router;
  std::thread answerer([&router] {
    std::vector<zmq::message_t> frames;
    auto& socket = router.socket();
    socket.set(zmq::sockopt::rcvtimeo, 5000);
    if (!zmq::recv_multipart(socket, std::back_inserter(frames))) return;
    const v1::Envelope request = decode(frames.back().to_string_view());
    const std::string identity = frames.front().to_string();
    auto send = [&](v1::Envelope envelope, uint64_t sequence) {
      envelope.set_protocol_version(kProtocolVersion);
      envelope.set_sequence(sequence);
      socket.send(zmq::buffer(identity), zmq::send_flags::sndmore);
      socket.send(zmq::buffer(encode(envelope)));
    };
    send(make_error(v1::ERROR_CODE_INTERNAL, "stale"), request.sequence() - 1);
    send(interface_state(99), request.sequence() - 1);
    send(interface_state(request.fem_advance().increment()), request.sequence());
  });
  ClientOptions options = quick(3s, 0);
  options.first_sequence = 10;
  Client client("fem_service", router.endpoint(), options);
  const v1::Envelope reply = client.request(fem_advance(5), Idempotent::kNo);
  answerer.join();
  EXPECT_EQ(reply.sequence(), 10u);
  EXPECT_EQ(reply.interface_state().increment(), 5u);
}

TEST(WireServerClient, HandlerExceptionsBecomeRemoteErrors) {
  ServerThread server([](const v1::Envelope& request, Progress&) -> v1::Envelope {
    if (request.has_fem_setup()) {
      throw ServiceError(v1::ERROR_CODE_INVALID_SETUP, "magnet_width must be positive, got -1");
    }
    if (request.fem_advance().increment() == 13) throw std::runtime_error("boom");
    if (request.fem_advance().increment() == 14) throw 42;
    return interface_state(request.fem_advance().increment());
  });
  Client client("fem_service", server.endpoint(), quick(2s, 0));
  client.hello(v1::ROLE_FEM);
  v1::Envelope setup;
  setup.mutable_fem_setup()->set_backend("kinematic");
  try {
    client.request(setup, Idempotent::kNo);
    FAIL() << "setup accepted";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INVALID_SETUP);
    EXPECT_EQ(e.remote_message(), "magnet_width must be positive, got -1");
    EXPECT_TRUE(contains(e.what(), "fem_service refused 'fem_setup' (sequence 2): INVALID_SETUP"))
        << e.what();
  }
  try {
    client.request(fem_advance(13), Idempotent::kNo);
    FAIL() << "advance 13 accepted";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INTERNAL);
    EXPECT_EQ(e.remote_message(), "boom");
  }
  try {
    client.request(fem_advance(14), Idempotent::kNo);
    FAIL() << "advance 14 accepted";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INTERNAL);
    EXPECT_TRUE(contains(e.remote_message(), "unknown exception")) << e.what();
  }
  // The service keeps serving after a failed request.
  EXPECT_EQ(client.request(fem_advance(3), Idempotent::kNo).interface_state().increment(), 3u);
  // A reply kind sent as a request is refused by the wire layer.
  try {
    client.request(interface_state(1), Idempotent::kNo);
    FAIL() << "a reply kind was served";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST);
  }
}

v1::Envelope big_advance_reply(std::size_t doubles) {
  v1::Envelope envelope = interface_state(1);
  for (std::size_t i = 0; i < doubles; ++i) envelope.mutable_interface_state()->add_coords(1.0 * i);
  return envelope;
}

TEST(WireServerClient, OversizeMessagesAreRefused) {
  std::atomic<int> calls{0};
  ServerOptions options;
  options.max_message_bytes = 4096;
  ServerThread server(
      [&calls](const v1::Envelope& request, Progress&) {
        ++calls;
        if (request.fem_advance().increment() == 2) return big_advance_reply(4096);  // ~32 KiB
        return interface_state(request.fem_advance().increment());
      },
      options);
  v1::Envelope big_request = fem_advance(1);
  big_request.mutable_fem_advance()->set_prescribed_pressure(1.0);
  auto* unknown = big_request.mutable_fem_advance()->GetReflection()->MutableUnknownFields(
      big_request.mutable_fem_advance());
  unknown->AddLengthDelimited(1000, std::string(64 * 1024, 'x'));

  // The client refuses to send above its own limit.
  {
    ClientOptions small = quick(2s, 0);
    small.max_message_bytes = 1024;
    Client client("fem_service", server.endpoint(), small);
    client.hello(v1::ROLE_FEM);
    try {
      client.request(big_request, Idempotent::kYes);
      FAIL() << "an oversize request was sent";
    } catch (const ProtocolError& e) {
      EXPECT_TRUE(contains(e.what(), "cannot send 'fem_advance' (sequence 2) to fem_service"))
          << e.what();
      EXPECT_TRUE(contains(e.what(), "above the message limit of 1.0 KiB (1024 bytes)"))
          << e.what();
    }
  }
  Client client("fem_service", server.endpoint(), quick(300ms, 0));
  client.hello(v1::ROLE_FEM);
  // Above the server's limit: ZeroMQ drops it there; the client sees silence.
  EXPECT_THROW(client.request(big_request, Idempotent::kNo), PeerLost);
  EXPECT_EQ(calls, 0);
  // A reply above the server's limit becomes an Error that says so.
  try {
    client.request(fem_advance(2), Idempotent::kNo);
    FAIL() << "an oversize reply was sent";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.code(), v1::ERROR_CODE_INTERNAL);
    EXPECT_TRUE(contains(e.remote_message(), "the reply does not fit")) << e.what();
  }
  EXPECT_EQ(client.request(fem_advance(3), Idempotent::kNo).interface_state().increment(), 3u);
  EXPECT_EQ(calls, 2);
}

// Issue 17: the client set no ZMQ_MAXMSGSIZE, so a reply above its limit was read whole into
// memory and only then refused (ProtocolError "sent a bad reply"). Now the socket refuses it
// unread: the connection drops, the reply never arrives, and PeerLost says what may be why.
TEST(WireServerClient, OversizeReplyIsRefusedByTheClientSocket) {
  ServerThread server([](const v1::Envelope&, Progress&) { return big_advance_reply(4096); });
  ClientOptions small = quick(300ms, 0);
  small.max_message_bytes = 4096;
  Client client("fem_service", server.endpoint(), small);
  client.hello(v1::ROLE_FEM);
  try {
    client.request(fem_advance(1), Idempotent::kNo);
    FAIL() << "an oversize reply was taken";
  } catch (const PeerLost& e) {
    EXPECT_TRUE(contains(e.what(), "did not answer 'fem_advance' (sequence 2)")) << e.what();
    EXPECT_TRUE(contains(e.what(), "a reply above this client's limit of 4096 bytes is dropped"))
        << e.what();
  } catch (const std::exception& e) {
    FAIL() << "refused after it was read: " << e.what();
  }
}

TEST(WireServerClient, ProgressIsClamped) {
  Progress progress;
  progress.set("packing", 1.5);
  EXPECT_EQ(progress.snapshot().fraction, 1.0);
  EXPECT_EQ(progress.snapshot().activity, "packing");
  progress.set_fraction(std::nan(""));
  EXPECT_EQ(progress.snapshot().fraction, 0.0);
  progress.set_fraction(-2.0);
  EXPECT_EQ(progress.snapshot().fraction, 0.0);
  progress.set_fraction(0.25);
  EXPECT_EQ(progress.snapshot().fraction, 0.25);
}

TEST(WireServerClient, BadOptionsAreRefused) {
  ServerOptions options;
  options.heartbeat_interval = 0ms;
  EXPECT_THROW(Server("tcp://127.0.0.1:*", fem_identity(), options), WireError);
  EXPECT_THROW(Server("nonsense://x", fem_identity(), {}), WireError);
  EXPECT_THROW(Client("fem_service", "tcp://127.0.0.1:1", quick(0ms, 0)), WireError);
}

}  // namespace
}  // namespace mushy::wire

namespace mushy::wire {
namespace {

// Issue 17: error texts that quoted raw bytes (of a corrupted state file) made replies no
// protobuf could parse. Any Error a handler raises reaches the client as valid UTF-8, the
// well-formed characters kept.
TEST(WireServerClient, ErrorsWithRawBytesArriveAsValidUtf8) {
  const std::string raw = std::string("bad \xff\xfe byte, cut \xe2\x82 and fine \xe2\x82\xac ") +
                          std::string("\xed\xa0\x80 surrogate \xc0\xaf overlong");
  ServerThread server([&](const v1::Envelope&, Progress&) -> v1::Envelope {
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST, raw);
  });
  Client client("fem_service", server.endpoint());
  client.hello(v1::ROLE_FEM);
  try {
    client.request(fem_advance(1), Idempotent::kYes);
    FAIL() << "no error";
  } catch (const RemoteError& e) {
    EXPECT_EQ(e.remote_message(),
              "bad ?? byte, cut ?? and fine \xe2\x82\xac ??? surrogate ?? overlong");
  }
}

TEST(WireProtocolText, ValidUtf8KeepsCharactersAndReplacesTheRest) {
  EXPECT_EQ(valid_utf8("plain ascii"), "plain ascii");
  EXPECT_EQ(valid_utf8("\xc3\xa9t\xc3\xa9 \xf0\x9f\x98\x80"), "\xc3\xa9t\xc3\xa9 \xf0\x9f\x98\x80");
  EXPECT_EQ(valid_utf8("\x80"), "?");
  EXPECT_EQ(valid_utf8("\xf4\x90\x80\x80"), "????");  // above U+10FFFF
  EXPECT_EQ(valid_utf8("\xe0\x80\xaf"), "???");       // overlong
  EXPECT_EQ(valid_utf8(std::string("a\0b", 3)), std::string("a\0b", 3));
  // Every byte string comes out as something protobuf takes as a string field.
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  v1::Envelope e = make_error(v1::ERROR_CODE_INTERNAL, all + all);
  v1::Envelope back;
  EXPECT_TRUE(back.ParseFromString(e.SerializeAsString()));
}

}  // namespace
}  // namespace mushy::wire
