// A wire fuzzer against the real services (issue 17): random bytes, mutated valid requests and
// structured envelopes with random field values, sent by a client holding the run's keys (the
// worst case: a buggy or compromised orchestrator). Every message must get an answer that is a
// valid envelope (an Error, a reply or a heartbeat) within the bound; the service must never
// crash or hang, and must answer a valid Hello afterwards.
//
// The suite sends 10^4 messages per service; MUSHY_FUZZ_MESSAGES=100000 build/bin/wire_fuzz_test
// is the long campaign. MUSHY_FUZZ_SEED changes the seed (default 1: the same messages each run).
#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/reflection.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/setup/case_setup.h"
#include "proto/wire/errors.h"
#include "proto/wire/protocol.h"
#include "service_process.h"
#include "support/case.h"

namespace mushy::e2e {
namespace {

namespace pb = google::protobuf;
using Clock = std::chrono::steady_clock;

std::uint64_t env_or(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtoull(v, nullptr, 10) : fallback;
}

// Random values that hurt: extremes, NaN, inf, signs, odd strings.
struct Chaos {
  std::mt19937_64 rng;
  explicit Chaos(std::uint64_t seed) : rng(seed) {}
  std::uint64_t below(std::uint64_t n) { return n ? rng() % n : 0; }
  bool coin(int one_in) { return below(static_cast<std::uint64_t>(one_in)) == 0; }
  double real() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const double picks[] = {0.0,    -0.0,   1.0,
                            -1.0,   1e-300, 1e300,
                            kInf,   -kInf,  std::numeric_limits<double>::quiet_NaN(),
                            5e-324, 0.5,    2.0,
                            1e9,    1e-9};
    if (coin(2)) return picks[below(std::size(picks))];
    return std::ldexp(static_cast<double>(rng() % 2000001) / 1e6 - 1.0,
                      static_cast<int>(below(80)) - 40);
  }
  std::uint64_t integer() {
    const std::uint64_t picks[] = {
        0, 1, 2, 3, 7, 100, 4294967295ull, 2147483648ull, 18446744073709551615ull, 1000000};
    return coin(2) ? picks[below(std::size(picks))] : rng() % 5000;
  }
  std::string bytes(std::size_t max) {
    std::string s(below(max + 1), '\0');
    for (auto& c : s) c = static_cast<char>(rng());
    return s;
  }
  std::string text() {
    const char* picks[] = {"", "k2.state", "../x", "/tmp/x", "a/b", "\xff\xfe", "t", "x y"};
    return coin(2) ? std::string(picks[below(std::size(picks))]) : bytes(12);
  }
};

void fill(pb::Message& m, Chaos& c, int depth);

void fill_field(pb::Message& m, const pb::FieldDescriptor* f, Chaos& c, int depth) {
  const pb::Reflection* r = m.GetReflection();
  const bool repeated = f->is_repeated();
  const int n = repeated ? static_cast<int>(c.below(depth > 1 ? 3 : 8)) : 1;
  for (int i = 0; i < n; ++i) {
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        repeated ? r->AddDouble(&m, f, c.real()) : r->SetDouble(&m, f, c.real());
        break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT:
        repeated ? r->AddFloat(&m, f, static_cast<float>(c.real()))
                 : r->SetFloat(&m, f, static_cast<float>(c.real()));
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        repeated ? r->AddUInt32(&m, f, static_cast<std::uint32_t>(c.integer()))
                 : r->SetUInt32(&m, f, static_cast<std::uint32_t>(c.integer()));
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        repeated ? r->AddUInt64(&m, f, c.integer()) : r->SetUInt64(&m, f, c.integer());
        break;
      case pb::FieldDescriptor::CPPTYPE_INT32:
        repeated ? r->AddInt32(&m, f, static_cast<std::int32_t>(c.integer()))
                 : r->SetInt32(&m, f, static_cast<std::int32_t>(c.integer()));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        repeated ? r->AddInt64(&m, f, static_cast<std::int64_t>(c.integer()))
                 : r->SetInt64(&m, f, static_cast<std::int64_t>(c.integer()));
        break;
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        repeated ? r->AddBool(&m, f, c.coin(2)) : r->SetBool(&m, f, c.coin(2));
        break;
      case pb::FieldDescriptor::CPPTYPE_ENUM: {
        // Any number, named or not (proto3 keeps unknown enum values).
        const int v = c.coin(3)
                          ? static_cast<int>(c.integer() % 7)
                          : f->enum_type()
                                ->value(static_cast<int>(c.below(f->enum_type()->value_count())))
                                ->number();
        repeated ? r->AddEnumValue(&m, f, v) : r->SetEnumValue(&m, f, v);
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_STRING: {
        // Valid UTF-8 only: a string field with other bytes is no envelope (it fails to
        // encode here, and arrives as random bytes in the other generators).
        std::string s = c.text();
        for (auto& ch : s) ch = static_cast<char>(0x20 + (static_cast<unsigned char>(ch) % 95));
        repeated ? r->AddString(&m, f, s) : r->SetString(&m, f, s);
        break;
      }
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        if (depth < 4)
          fill(repeated ? *r->AddMessage(&m, f) : *r->MutableMessage(&m, f), c, depth + 1);
        break;
    }
  }
}

void fill(pb::Message& m, Chaos& c, int depth) {
  const pb::Descriptor* d = m.GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->containing_oneof()) continue;
    if (c.coin(3)) continue;  // leave some unset
    fill_field(m, f, c, depth);
  }
}

// A request of a random kind, its fields random (but the version right often enough to pass
// the first check); never Shutdown, which would only end the campaign.
v1::Envelope structured(Chaos& c) {
  v1::Envelope e;
  e.set_protocol_version(c.coin(8) ? static_cast<std::uint32_t>(c.integer())
                                   : wire::kProtocolVersion);
  e.set_sequence(c.integer());
  e.set_sender(static_cast<v1::Role>(c.below(4)));
  switch (c.below(8)) {
    case 0:
      fill(*e.mutable_hello(), c, 1);
      break;
    case 1:
      fill(*e.mutable_fem_setup(), c, 1);
      break;
    case 2:
      fill(*e.mutable_dem_setup(), c, 1);
      break;
    case 3:
      fill(*e.mutable_fem_advance(), c, 1);
      break;
    case 4:
      fill(*e.mutable_dem_advance(), c, 1);
      break;
    case 5:
      fill(*e.mutable_save_state(), c, 1);
      break;
    case 6:
      fill(*e.mutable_restore_state(), c, 1);
      break;
    default:
      fill(*e.mutable_dem_report(), c, 1);
      break;  // a reply sent as a request
  }
  return e;
}

std::string mutated(const std::string& valid, Chaos& c) {
  std::string s = valid;
  const int edits = 1 + static_cast<int>(c.below(6));
  for (int i = 0; i < edits && !s.empty(); ++i) {
    const std::size_t at = c.below(s.size());
    switch (c.below(4)) {
      case 0:
        s[at] = static_cast<char>(s[at] ^ (1 << c.below(8)));
        break;
      case 1:
        s.insert(at, c.bytes(8));
        break;
      case 2:
        s.erase(at, 1 + c.below(8));
        break;
      default:
        s.resize(at);
        break;
    }
  }
  return s;
}

// What a run sends, from a real case (cases/tests/small_capsule.toml): the seeds of the
// mutations, so that many mutants are nearly valid and reach the services' own checks.
std::vector<std::string> corpus(const std::string& exe) {
  const Case c = Case::load(kSource / "cases/tests/small_capsule.toml", {});
  std::vector<v1::Envelope> e(7);
  for (auto& x : e) {
    x.set_protocol_version(wire::kProtocolVersion);
    x.set_sequence(7);
    x.set_sender(v1::ROLE_ORCHESTRATOR);
  }
  e[0].mutable_hello()->set_role(v1::ROLE_ORCHESTRATOR);
  *e[1].mutable_dem_setup() = orchestrator::make_dem_setup(c);
  *e[2].mutable_fem_setup() = orchestrator::make_fem_setup(c);
  {
    // The DEM's initial interface is what the FEM answers its setup with, as in a run.
    ServiceProcess fem("fem_kinematic", "fem_service", "fuzz_corpus_" + exe);
    fem.client.hello(v1::ROLE_FEM);
    *e[1].mutable_dem_setup()->mutable_initial_interface() =
        fem.ask(e[2]).setup_reply().interface();
  }
  e[3].mutable_dem_advance()->set_increment(1);
  *e[3].mutable_dem_advance()->mutable_target() = e[1].dem_setup().initial_interface();
  e[3].mutable_dem_advance()->mutable_target()->set_increment(1);
  e[3].mutable_dem_advance()->mutable_target()->set_time(1e-4);  // a few steps
  e[4].mutable_save_state()->set_tag("t");
  e[4].mutable_save_state()->set_file("k.state");
  e[5].mutable_restore_state()->set_tag("t");
  e[5].mutable_restore_state()->set_file("k.state");
  e[6].mutable_fem_advance()->set_increment(1);
  std::vector<std::string> out;
  for (auto& x : e) out.push_back(x.SerializeAsString());
  return out;
}

struct Campaign {
  std::uint64_t sent = 0, answered = 0, skipped = 0, busy_at_end = 0;
  std::map<std::string, std::uint64_t> answers;  // by reply kind / error code: the coverage
  std::string failure;                           // first crash, hang or invalid reply
  std::string first_busy;  // the first request that kept the service busy (a heartbeat)
};

// Sends `messages` fuzzed messages to a fresh service (restarted every 2,000 messages so that
// setups, not only "already set up", are exercised).
Campaign fuzz(const std::string& exe, std::uint64_t messages, std::uint64_t seed) {
  Campaign out;
  Chaos c(seed);
  const std::vector<std::string> seeds = corpus(exe);
  int batch = 0;
  constexpr auto kBound = std::chrono::seconds(10);  // an answer (any envelope) within this
  while (out.sent < messages && out.failure.empty()) {
    ServiceProcess svc(exe, exe, "fuzz_" + exe, scratch("fuzz_states_" + exe));
    zmq::context_t context(1);
    zmq::socket_t dealer(context, zmq::socket_type::dealer);
    dealer.set(zmq::sockopt::linger, 0);
    zmq_setsockopt(dealer.handle(), ZMQ_CURVE_SERVERKEY, svc.keys.client.server_public.c_str(), 41);
    zmq_setsockopt(dealer.handle(), ZMQ_CURVE_PUBLICKEY, svc.keys.client.client_public.c_str(), 41);
    zmq_setsockopt(dealer.handle(), ZMQ_CURVE_SECRETKEY, svc.keys.client.client_secret.c_str(), 41);
    dealer.connect(svc.child.endpoint());
    // The handshake first, so that requests reach the service's own checks, not only "hello
    // first"; every 8th message is then sent as it is, unshaken.
    svc.client.hello(exe == "dem_service" ? v1::ROLE_DEM : v1::ROLE_FEM);
    // Every other service is set up first, so that advances, saves and restores reach the
    // scene (the setups of the others reach the setup checks).
    if (++batch % 2 == 0) {
      v1::Envelope setup;
      setup.ParseFromString(seeds[exe == "dem_service" ? 1 : 2]);
      svc.client.request(setup, wire::Idempotent::kYes);
    }
    for (int k = 0; k < 2000 && out.sent < messages; ++k) {
      std::string bytes;
      switch (c.below(3)) {
        case 0:
          bytes = c.bytes(600);
          break;
        case 1:
          bytes = mutated(seeds[c.below(seeds.size())], c);
          break;
        default: {
          const v1::Envelope e = structured(c);
          if (!e.SerializeToString(&bytes)) bytes = c.bytes(64);
        }
      }
      v1::Envelope probe;
      if (probe.ParseFromString(bytes) && probe.has_shutdown()) {
        ++out.skipped;  // a Shutdown would end the service, as it should
        continue;
      }
      dealer.send(zmq::buffer(bytes), zmq::send_flags::none);
      ++out.sent;
      // Wait for one valid envelope back; drain heartbeats of a busy service up to the bound.
      const auto deadline = Clock::now() + kBound;
      bool got = false;
      while (!got && Clock::now() < deadline) {
        zmq::pollitem_t item{static_cast<void*>(dealer), 0, ZMQ_POLLIN, 0};
        zmq::poll(&item, 1, std::chrono::milliseconds(100));
        if (auto reason = svc.child.exit_reason()) {
          out.failure = exe + " " + *reason + " after message " + std::to_string(out.sent);
          return out;
        }
        if (!(item.revents & ZMQ_POLLIN)) continue;
        zmq::message_t reply;
        (void)dealer.recv(reply, zmq::recv_flags::none);
        v1::Envelope answer;
        if (!answer.ParseFromArray(reply.data(), static_cast<int>(reply.size()))) {
          out.failure = exe + ": reply to message " + std::to_string(out.sent) +
                        " is no valid envelope (" + std::to_string(reply.size()) + " bytes)";
          return out;
        }
        // A heartbeat says busy: the next message is then refused as busy, which answers too.
        got = true;
        std::string kind = wire::payload_name(answer);
        if (answer.has_error())
          kind += " " + v1::ErrorCode_Name(answer.error().code()) + " " +
                  answer.error().message().substr(0, 24);
        ++out.answers[kind];
        if (answer.has_heartbeat() && out.first_busy.empty()) {
          v1::Envelope sent;
          out.first_busy = sent.ParseFromString(bytes) ? sent.ShortDebugString().substr(0, 1500)
                                                       : "(no envelope)";
        }
      }
      if (!got) {
        out.failure = exe + ": no answer within 10 s to message " + std::to_string(out.sent);
        return out;
      }
      ++out.answered;
    }
    // Still alive and sane: a proper Hello is answered.
    // (A service still busy with a long but valid request refuses it as busy, a valid answer
    // too; then Shutdown must interrupt it.)
    try {
      svc.client.hello(exe == "dem_service" ? v1::ROLE_DEM : v1::ROLE_FEM);
    } catch (const wire::RemoteError& e) {
      if (e.remote_message().find("is busy serving") == std::string::npos) {
        out.failure = exe + ": a valid Hello after the fuzzing failed: " + e.what();
      } else {
        ++out.busy_at_end;
        svc.client.shutdown();
        if (!svc.child.wait(std::chrono::seconds(3)))
          out.failure = exe + ": busy at the end, and still running 3 s after Shutdown";
      }
    } catch (const std::exception& e) {
      out.failure = exe + ": a valid Hello after the fuzzing failed: " + e.what();
    }
  }
  return out;
}

class WireFuzz : public ::testing::TestWithParam<const char*> {};

void ignore_protobuf_log(pb::LogLevel, const char*, int, const std::string&) {}

TEST_P(WireFuzz, NoCrashNoHangEveryAnswerValid) {
  pb::SetLogHandler(&ignore_protobuf_log);  // our own probes of invalid bytes, not findings
  const std::uint64_t messages = env_or("MUSHY_FUZZ_MESSAGES", 10000);
  const std::uint64_t seed = env_or("MUSHY_FUZZ_SEED", 1);
  const auto t0 = Clock::now();
  const Campaign r = fuzz(GetParam(), messages, seed);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_EQ(r.failure, "");
  EXPECT_EQ(r.sent, messages);
  EXPECT_EQ(r.answered, r.sent);
  RecordProperty("messages", std::to_string(r.sent));
  RecordProperty("skipped_shutdowns", std::to_string(r.skipped));
  RecordProperty("busy_at_the_end", std::to_string(r.busy_at_end));
  RecordProperty("seconds", std::to_string(s));
  std::printf(
      "%s: %llu messages, %llu answered, %llu shutdowns skipped, busy at the end of %llu "
      "of the services (Shutdown interrupted them), %.1f s\n",
      GetParam(), static_cast<unsigned long long>(r.sent),
      static_cast<unsigned long long>(r.answered), static_cast<unsigned long long>(r.skipped),
      static_cast<unsigned long long>(r.busy_at_end), s);
  for (const auto& [kind, n] : r.answers)
    if (n * 200 >= r.sent)
      std::printf("  %6llu  %s\n", static_cast<unsigned long long>(n), kind.c_str());
  std::printf("  (%zu kinds of answer in all)\n", r.answers.size());
  if (!r.first_busy.empty()) std::printf("  first long request: %s\n", r.first_busy.c_str());
}

INSTANTIATE_TEST_SUITE_P(Services, WireFuzz, ::testing::Values("dem_service", "fem_kinematic"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace mushy::e2e
