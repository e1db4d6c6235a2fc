// What one coupling exchange costs on the wire, against a bare ZeroMQ round trip of the same
// bytes over the same transport, side by side in one run (see bench/README.md):
//
//   bare_process/X   DEALER -> ROUTER -> DEALER of exactly the encoded request and reply sizes
//                    of exchange X, the ROUTER in a child process (this binary, --serve-bare);
//   bare_thread/X    the same with the ROUTER on a thread of this process;
//   wire_process/X   wire::Client <-> wire::Server (envelope, sequence, heartbeat worker,
//                    reply cache, serialisation) in a child process (--serve-wire) whose handler
//                    returns the prebuilt reply at once;
//   wire_thread/X    the same with the server on a thread;
//   fem_kinematic/fem  the real fem_kinematic service executable: FemSetup once, then FemAdvance;
//                    the wire benchmarks are paired: each iteration also makes one bare round
//                    trip over the same kind of peer, so their ratio is measured under one load;
//   serialise/X      encode + decode of the request and of the reply envelope (both sides' work);
//   handoff/...      a model of the wire::Server's per-request hand-off to its worker thread;
//   compute/...      the FEM side's own work in-process: KinematicBackend::advance and the whole
//                    FemService::handle, so the real service's time can be split.
//
// X = dem: DemAdvance{target = the kinematic backend's 64-node interface of the default case}
//          -> DemReport (4 x 4 distribution grid, 64 segment pressures, no frame);
//     fem: FemAdvance -> InterfaceState (the same 64-node interface).
// The transport is the services' default: tcp://127.0.0.1 (orchestrator/service_handle.cc).
// Every receive has a timeout (kReceiveTimeout), so a lost peer fails a benchmark instead of
// hanging it.
#include <benchmark/benchmark.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "bench/coupling_exchanges.h"
#include "bench/ratio_reporter.h"
#include "fem_service/backends/kinematic/kinematic_backend.h"
#include "fem_service/fem_service.h"
#include "mushy/v1/mushy.pb.h"
#include "proto/wire/child_process.h"
#include "proto/wire/client.h"
#include "proto/wire/errors.h"
#include "proto/wire/protocol.h"
#include "proto/wire/server.h"
#include "proto/wire/service_main.h"

namespace mushy::bench {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::chrono::milliseconds kReceiveTimeout{5000};
constexpr std::chrono::milliseconds kStartupTimeout{10000};
constexpr const char* kTransport = "tcp://127.0.0.1:*";  // as ServiceHandle starts the services

// ---------------------------------------------------------------- the bare ZeroMQ peer

// A ROUTER that answers each request with a reply of the size named in the request's first 4
// bytes (the rest of the request is padding to the envelope's size). An empty request stops it.
// Polls with a timeout so that `stop` (thread) or the parent's death (process) end it.
void serve_bare(zmq::socket_t& router, const std::atomic<bool>& stop, pid_t parent) {
  std::map<std::uint32_t, std::string> replies;
  while (!stop.load()) {
    if (parent > 0 && ::getppid() != parent) return;
    std::vector<zmq::pollitem_t> items = {{static_cast<void*>(router), 0, ZMQ_POLLIN, 0}};
    try {
      zmq::poll(items, std::chrono::milliseconds{200});
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      continue;
    }
    while (true) {
      std::vector<zmq::message_t> frames;
      if (!zmq::recv_multipart(router, std::back_inserter(frames), zmq::recv_flags::dontwait))
        break;
      if (frames.size() != 2) continue;  // [peer identity, payload] from a DEALER
      const zmq::message_t& payload = frames[1];
      const bool last = payload.size() < sizeof(std::uint32_t);
      std::uint32_t size = 0;
      if (!last) std::memcpy(&size, payload.data(), sizeof size);
      std::string& reply = replies[size];
      if (reply.size() != size) reply.assign(size, 'r');
      router.send(frames[0], zmq::send_flags::sndmore);
      router.send(zmq::buffer(reply), zmq::send_flags::none);
      if (last) return;
    }
  }
}

int bare_service_main() {
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  const pid_t parent = ::getppid();
  zmq::context_t context{1};
  zmq::socket_t router{context, zmq::socket_type::router};
  router.set(zmq::sockopt::linger, 2000);
  router.bind(kTransport);
  std::printf("MUSHY_ENDPOINT %s\n", router.get(zmq::sockopt::last_endpoint).c_str());
  std::fflush(stdout);
  const std::atomic<bool> never{false};
  serve_bare(router, never, parent);
  return 0;
}

// The canned service: a wire::Server whose handler answers the exchange's request kind with
// its prebuilt reply (payload only: the server stamps version, sequence and sender).
wire::Server::Handler canned_handler(const Exchange& x) {
  v1::Envelope reply = x.reply;
  reply.clear_protocol_version();
  reply.clear_sequence();
  reply.clear_sender();
  const auto kind = x.request.payload_case();
  return [reply, kind](const v1::Envelope& request, wire::Progress&) {
    if (request.payload_case() != kind)
      throw wire::ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                               "the canned service serves only '" + wire::payload_name(kind) +
                                   "', got '" + wire::payload_name(request) + "'");
    return reply;
  };
}

wire::ServiceIdentity canned_identity(const Exchange& x) {
  return {x.service_role, "canned", {}, "canned_" + x.name + "_service", ""};
}

// ---------------------------------------------------------------- peers of the benchmarks

std::filesystem::path self_executable() {
  std::array<char, 4096> buf{};
  const ssize_t n = ::readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
  return std::filesystem::path(std::string(buf.data(), static_cast<std::size_t>(n)));
}

std::filesystem::path log_dir() {
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("coupling_bench." + std::to_string(::getpid()));
  return dir;
}

wire::ChildProcess spawn(const std::string& executable, std::vector<std::string> args,
                         const std::string& log_name) {
  return wire::ChildProcess::spawn(executable, std::move(args), log_dir() / (log_name + ".log"),
                                   kStartupTimeout);
}

// Service arguments as ServiceHandle passes them (transport defaults), but unauthenticated:
// a run's children are keyed (CURVE), whose cost these numbers leave out.
std::vector<std::string> service_args() {
  return {"--bind",           kTransport, "--heartbeat-ms",     "500",
          "--max-message-mb", "256",      "--exit-with-parent", "--insecure"};
}

wire::ClientOptions client_options(const std::optional<wire::ChildProcess>& child) {
  wire::ClientOptions o;
  o.liveness = kReceiveTimeout;
  o.retries = 0;  // a lost reply fails the benchmark after kReceiveTimeout
  if (child) o.peer_check = child->peer_check();
  return o;
}

// A bare DEALER connected to a bare ROUTER (thread or child process).
class BarePeer {
 public:
  explicit BarePeer(bool in_process) {
    if (in_process) {
      router_.emplace(server_context_, zmq::socket_type::router);
      router_->set(zmq::sockopt::linger, 0);
      router_->bind(kTransport);
      endpoint_ = router_->get(zmq::sockopt::last_endpoint);
      thread_ = std::thread([this] { serve_bare(*router_, stop_, 0); });
    } else {
      child_.emplace(spawn(self_executable(), {"--serve-bare"}, "bare"));
      endpoint_ = child_->endpoint();
    }
    dealer_.set(zmq::sockopt::linger, 0);
    dealer_.connect(endpoint_);
  }
  ~BarePeer() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (child_) {
      try {
        dealer_.send(zmq::message_t(), zmq::send_flags::dontwait);  // asks it to stop
      } catch (const zmq::error_t&) {
      }
      if (!child_->wait(std::chrono::milliseconds{2000})) child_->terminate();
    }
  }
  BarePeer(const BarePeer&) = delete;
  BarePeer& operator=(const BarePeer&) = delete;

  // One round trip; an error message when the reply is late or of the wrong size.
  std::optional<std::string> round_trip(const std::string& request, std::size_t reply_size) {
    dealer_.send(zmq::buffer(request), zmq::send_flags::none);
    std::vector<zmq::pollitem_t> items = {{static_cast<void*>(dealer_), 0, ZMQ_POLLIN, 0}};
    if (zmq::poll(items, kReceiveTimeout) == 0)
      return "no reply within " + std::to_string(kReceiveTimeout.count()) + " ms from " + endpoint_;
    zmq::message_t reply;
    if (!dealer_.recv(reply, zmq::recv_flags::dontwait)) return std::string("lost reply");
    if (reply.size() != reply_size)
      return "reply of " + std::to_string(reply.size()) + " bytes, expected " +
             std::to_string(reply_size);
    return std::nullopt;
  }

 private:
  zmq::context_t server_context_{1};
  std::optional<zmq::socket_t> router_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::optional<wire::ChildProcess> child_;
  std::string endpoint_;
  zmq::context_t context_{1};
  zmq::socket_t dealer_{context_, zmq::socket_type::dealer};
};

// A wire::Client talking to a wire::Server: canned (thread or child process) or the real
// fem_kinematic executable (set up once with an endless stroke).
class WirePeer {
 public:
  enum class Kind { kThread, kProcess, kFemKinematic };

  WirePeer(Kind kind, const Exchange& x) {
    v1::Role role = x.service_role;
    if (kind == Kind::kThread) {
      server_ = std::make_unique<wire::Server>(kTransport, canned_identity(x));
      thread_ = std::thread([this, handler = canned_handler(x)] { server_->serve(handler); });
      endpoint_ = server_->endpoint();
    } else if (kind == Kind::kProcess) {
      std::vector<std::string> args = {"--serve-wire", x.name};
      for (auto& a : service_args()) args.push_back(a);
      child_.emplace(spawn(self_executable(), args, "wire_" + x.name));
      endpoint_ = child_->endpoint();
    } else {
      const auto exe = self_executable().parent_path() / "fem_kinematic";
      child_.emplace(spawn(exe, service_args(), "fem_kinematic"));
      endpoint_ = child_->endpoint();
      role = v1::ROLE_FEM;
    }
    const std::string name = kind == Kind::kFemKinematic ? "fem_kinematic"
                             : kind == Kind::kProcess    ? "canned_" + x.name + "_service"
                                                         : "canned_" + x.name + "_thread";
    client_ = std::make_unique<wire::Client>(name, endpoint_, client_options(child_));
    client_->hello(role);
    if (kind == Kind::kFemKinematic) {
      v1::Envelope setup;
      *setup.mutable_fem_setup() = default_fem_setup(kEndlessIncrements);
      client_->request_expecting(setup, v1::Envelope::kSetupReply, wire::Idempotent::kYes);
    }
  }
  ~WirePeer() {
    bool stopped = false;
    try {
      client_->shutdown();
      stopped = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "coupling_bench: shutdown of %s: %s\n", endpoint_.c_str(), e.what());
    }
    if (thread_.joinable()) {
      if (stopped) {
        thread_.join();
      } else {
        std::fflush(nullptr);
        std::_Exit(1);  // a server thread that did not stop cannot be joined
      }
    }
    if (child_ && !child_->wait(std::chrono::milliseconds{2000})) child_->terminate();
  }
  WirePeer(const WirePeer&) = delete;
  WirePeer& operator=(const WirePeer&) = delete;

  wire::Client& client() { return *client_; }
  // The next increment of the endless stroke (fem_kinematic only).
  std::uint32_t next_increment() { return ++increment_; }

 private:
  std::unique_ptr<wire::Server> server_;
  std::thread thread_;
  std::optional<wire::ChildProcess> child_;
  std::string endpoint_;
  std::unique_ptr<wire::Client> client_;
  std::uint32_t increment_ = 0;
};

// Peers are started on first use (a filtered run starts only what it needs) and kept for the
// whole run, so repetitions reuse them and the endless stroke keeps counting.
std::map<std::string, std::unique_ptr<BarePeer>> bare_peers;
std::map<std::string, std::unique_ptr<WirePeer>> wire_peers;

BarePeer& bare_peer(bool in_process) {
  auto& p = bare_peers[in_process ? "thread" : "process"];
  if (!p) p = std::make_unique<BarePeer>(in_process);
  return *p;
}

WirePeer& wire_peer(WirePeer::Kind kind, const Exchange& x) {
  const std::string key = std::to_string(static_cast<int>(kind)) + "/" + x.name;
  auto& p = wire_peers[key];
  if (!p) p = std::make_unique<WirePeer>(kind, x);
  return *p;
}

// ---------------------------------------------------------------- the benchmarks

// Durations of single exchanges. The machine is shared: a preempted exchange costs a scheduler
// slice, so the medians of single exchanges are reported, not the mean over the loop.
class Samples {
 public:
  explicit Samples(benchmark::State& state) {
    seconds_.reserve(static_cast<std::size_t>(std::min<benchmark::IterationCount>(
        state.max_iterations, benchmark::IterationCount{1} << 22)));
  }
  template <class F>
  void time(F&& f) {
    const auto t0 = Clock::now();
    f();
    seconds_.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  double median() { return quantile(0.5); }
  // q = 0.1: the fast exchanges, those that no other process on the machine delayed.
  double quantile(double q) {
    if (seconds_.empty()) return 0.0;
    const auto at = seconds_.begin() +
                    static_cast<std::ptrdiff_t>(q * static_cast<double>(seconds_.size() - 1));
    std::nth_element(seconds_.begin(), at, seconds_.end());
    return *at;
  }
  double mean() const {
    double sum = 0.0;
    for (double s : seconds_) sum += s;
    return seconds_.empty() ? 0.0 : sum / static_cast<double>(seconds_.size());
  }

 private:
  std::vector<double> seconds_;
};

// per_exchange: median seconds of one exchange; mean_us: the mean, for the preemption tail.
void set_counters(benchmark::State& state, const Exchange& x, Samples& samples) {
  state.counters["per_exchange"] = samples.median();
  state.counters["mean_us"] = 1e6 * samples.mean();
  state.counters["req_B"] = static_cast<double>(x.request.ByteSizeLong());
  state.counters["rep_B"] = static_cast<double>(x.reply.ByteSizeLong());
}

// The bare round trip's request: the reply size in its first 4 bytes, padded to the request
// envelope's size.
std::string bare_request(const Exchange& x) {
  std::string request(x.request.ByteSizeLong(), 'q');
  const auto reply_size = static_cast<std::uint32_t>(x.reply.ByteSizeLong());
  std::memcpy(request.data(), &reply_size, sizeof reply_size);
  return request;
}

void bare(benchmark::State& state, const std::string& name, bool in_process) {
  const Exchange& x = exchange(name);
  const std::string request = bare_request(x);
  const std::size_t reply_size = x.reply.ByteSizeLong();
  Samples samples(state);
  try {
    BarePeer& peer = bare_peer(in_process);
    for (auto _ : state) {
      std::optional<std::string> error;
      samples.time([&] { error = peer.round_trip(request, reply_size); });
      if (error) {
        state.SkipWithError(error->c_str());
        return;
      }
    }
    set_counters(state, x, samples);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// Each iteration makes one bare round trip and one wire exchange over the same kind of peer, in
// alternating order, so that both see the same load; per_exchange is the wire exchange and
// wire_over_bare the ratio of the two medians of this run.
void through_wire(benchmark::State& state, const std::string& name, WirePeer::Kind kind) {
  const Exchange& x = exchange(name);
  const bool endless = kind == WirePeer::Kind::kFemKinematic;
  const std::string bare_bytes = bare_request(x);
  const std::size_t reply_size = x.reply.ByteSizeLong();
  Samples wire_samples(state), bare_samples(state);
  try {
    WirePeer& peer = wire_peer(kind, x);
    BarePeer& bare_side = bare_peer(kind == WirePeer::Kind::kThread);
    bool bare_first = true;
    for (auto _ : state) {
      std::optional<std::string> error;
      const auto bare_once = [&] {
        bare_samples.time([&] { error = bare_side.round_trip(bare_bytes, reply_size); });
      };
      if (bare_first) bare_once();
      wire_samples.time([&] {
        v1::Envelope request = x.request;  // the orchestrator builds each request afresh
        if (endless) request.mutable_fem_advance()->set_increment(peer.next_increment());
        v1::Envelope reply = peer.client().request_expecting(std::move(request), x.reply_case,
                                                             wire::Idempotent::kYes);
        benchmark::DoNotOptimize(reply);
      });
      if (!bare_first) bare_once();
      bare_first = !bare_first;
      if (error) {
        state.SkipWithError(error->c_str());
        return;
      }
    }
    set_counters(state, x, wire_samples);
    const double bare_median = bare_samples.median();
    state.counters["bare_us"] = 1e6 * bare_median;
    state.counters["wire_over_bare"] = state.counters["per_exchange"] / bare_median;
    state.counters["p10_ratio"] = wire_samples.quantile(0.1) / bare_samples.quantile(0.1);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void serialise(benchmark::State& state, const std::string& name) {
  const Exchange& x = exchange(name);
  Samples samples(state);
  for (auto _ : state) {
    samples.time([&] {
      const std::string request = wire::encode(x.request);
      v1::Envelope request_in = wire::decode(request);
      const std::string reply = wire::encode(x.reply);
      v1::Envelope reply_in = wire::decode(reply);
      benchmark::DoNotOptimize(request_in);
      benchmark::DoNotOptimize(reply_in);
    });
  }
  set_counters(state, x, samples);
}

// The FEM side's own work for one FemAdvance, in-process: the backend alone, or the whole
// service handler (checks, increment order, backend, copy into the reply envelope).
void kinematic_compute(benchmark::State& state, bool whole_service) {
  const Exchange& x = exchange("fem");
  const v1::FemSetup setup = default_fem_setup(kEndlessIncrements);
  fem::KinematicBackend backend;
  backend.setup(setup);
  fem::FemService service(std::make_unique<fem::KinematicBackend>());
  wire::Progress progress;
  v1::Envelope setup_request;
  *setup_request.mutable_fem_setup() = setup;
  service.handle(setup_request, progress);
  std::uint32_t k = 0;
  Samples samples(state);
  for (auto _ : state) {
    v1::Envelope request = x.request;
    request.mutable_fem_advance()->set_increment(++k);
    samples.time([&] {
      if (whole_service) {
        v1::Envelope reply = service.handle(request, progress);
        benchmark::DoNotOptimize(reply);
      } else {
        v1::InterfaceState reply = backend.advance(request.fem_advance(), progress);
        benchmark::DoNotOptimize(reply);
      }
    });
  }
  set_counters(state, x, samples);
}

// A model of the hand-off wire::Server makes per request (server.cc, class Worker): the job to
// a persistent worker thread under a mutex and condition variable, the worker's "done" through
// an inproc PAIR, the serving thread polling for it. Not the Server's code, its mechanism.
void worker_handoff(benchmark::State& state) {
  const Exchange& x = exchange("dem");
  zmq::context_t context{1};
  zmq::socket_t done(context, zmq::socket_type::pair);
  done.set(zmq::sockopt::linger, 0);
  done.bind("inproc://coupling-bench-handoff");
  std::mutex mutex;
  std::condition_variable wake;
  std::optional<v1::Envelope> job, reply;
  bool stop = false;
  std::thread worker([&] {
    zmq::socket_t note(context, zmq::socket_type::pair);
    note.set(zmq::sockopt::linger, 0);
    note.connect("inproc://coupling-bench-handoff");
    while (true) {
      v1::Envelope request;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stop || job.has_value(); });
        if (stop) return;
        request = std::move(*job);
        job.reset();
      }
      {
        std::lock_guard lock(mutex);
        reply = x.reply;
      }
      note.send(zmq::message_t(), zmq::send_flags::none);
    }
  });
  Samples samples(state);
  for (auto _ : state) {
    bool late = false;
    samples.time([&] {
      {
        std::lock_guard lock(mutex);
        job = x.request;
      }
      wake.notify_all();
      std::vector<zmq::pollitem_t> items = {{static_cast<void*>(done), 0, ZMQ_POLLIN, 0}};
      if (zmq::poll(items, kReceiveTimeout) == 0) {
        late = true;
        return;
      }
      zmq::message_t note;
      (void)done.recv(note, zmq::recv_flags::none);
      std::lock_guard lock(mutex);
      benchmark::DoNotOptimize(*reply);
      reply.reset();
    });
    if (late) {
      state.SkipWithError("the worker did not answer");
      break;
    }
  }
  {
    std::lock_guard lock(mutex);
    stop = true;
  }
  wake.notify_all();
  worker.join();
  set_counters(state, x, samples);
}

// Wire exchanges against the bare round trip over the same kind of peer (measured in another
// benchmark; the in-loop ratio is in the paired table); serialisation and compute against the
// process-hosted bare round trip of their exchange; the thread-hosted bare round trip against
// the process-hosted one.
std::string baseline(const std::string& name) {
  const auto slash = name.find('/');
  const std::string group = name.substr(0, slash);
  std::string x = name.substr(slash + 1);
  if (group == "compute") x = "fem";
  if (group == "handoff") return "bare_thread/dem";
  return (group == "wire_thread" ? "bare_thread/" : "bare_process/") + x;
}

// RatioReporter's summary, then the paired ratios (wire_over_bare of the wire benchmarks).
class CouplingReporter : public RatioReporter {
 public:
  using RatioReporter::RatioReporter;
  void ReportRuns(const std::vector<Run>& reports) override {
    RatioReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred || r.run_type != Run::RT_Iteration) continue;
      const auto ratio = r.counters.find("wire_over_bare");
      if (ratio == r.counters.end()) continue;
      Paired& p = paired_[{r.family_index, r.run_name.function_name}];
      p.ratio.push_back(ratio->second.value);
      p.bare.push_back(r.counters.at("bare_us").value);
      p.wire.push_back(1e6 * r.counters.at("per_exchange").value);
      p.p10_ratio.push_back(r.counters.at("p10_ratio").value);
    }
  }
  void Finalize() override {
    RatioReporter::Finalize();
    if (paired_.empty()) return;
    std::printf(
        "\nPaired: bare round trip and wire exchange alternating in one loop; medians of single "
        "exchanges per repetition, then the median over repetitions (min-max of the ratio); p10 "
        "ratio: the same for the 10th percentiles (the exchanges nothing else delayed)\n");
    std::printf("%-24s %6s %10s %10s %8s %16s %10s\n", "benchmark", "reps", "bare us", "wire us",
                "ratio", "ratio min-max", "p10 ratio");
    for (auto& [key, p] : paired_) {
      const auto [lo, hi] = std::minmax_element(p.ratio.begin(), p.ratio.end());
      const double lo_v = *lo, hi_v = *hi;
      std::printf("%-24s %6zu %10.1f %10.1f %8.3f %8.3f-%-7.3f %10.3f\n", key.second.c_str(),
                  p.ratio.size(), median(p.bare), median(p.wire), median(p.ratio), lo_v, hi_v,
                  median(p.p10_ratio));
    }
    std::fflush(stdout);
  }

 private:
  struct Paired {
    std::vector<double> ratio, bare, wire, p10_ratio;
  };
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  std::map<std::pair<std::int64_t, std::string>, Paired> paired_;
};

void register_all() {
  for (const std::string x : {"dem", "fem"}) {
    using Kind = WirePeer::Kind;
    benchmark::RegisterBenchmark(("bare_process/" + x).c_str(), bare, x, false)->UseRealTime();
    benchmark::RegisterBenchmark(("bare_thread/" + x).c_str(), bare, x, true)->UseRealTime();
    benchmark::RegisterBenchmark(("wire_process/" + x).c_str(), through_wire, x, Kind::kProcess)
        ->UseRealTime();
    benchmark::RegisterBenchmark(("wire_thread/" + x).c_str(), through_wire, x, Kind::kThread)
        ->UseRealTime();
    if (x == "fem")
      benchmark::RegisterBenchmark("fem_kinematic/fem", through_wire, x, Kind::kFemKinematic)
          ->UseRealTime();
    benchmark::RegisterBenchmark(("serialise/" + x).c_str(), serialise, x)->UseRealTime();
  }
  benchmark::RegisterBenchmark("handoff/server_worker_model", worker_handoff)->UseRealTime();
  benchmark::RegisterBenchmark("compute/kinematic_backend", kinematic_compute, false)
      ->UseRealTime();
  benchmark::RegisterBenchmark("compute/fem_service_handle", kinematic_compute, true)
      ->UseRealTime();
}

void print_sizes() {
  for (const std::string name : {"dem", "fem"}) {
    const Exchange& x = exchange(name);
    std::printf("%s: %s %zu B -> %s %zu B\n", name.c_str(), wire::payload_name(x.request).c_str(),
                x.request.ByteSizeLong(), wire::payload_name(x.reply).c_str(),
                x.reply.ByteSizeLong());
  }
  std::printf("transport %s, receive timeout %lld ms; logs of the child processes in %s\n",
              kTransport, static_cast<long long>(kReceiveTimeout.count()),
              log_dir().string().c_str());
}

}  // namespace

}  // namespace mushy::bench

int main(int argc, char** argv) {
  using namespace mushy::bench;
  // Child modes: this binary is also the peer of the bare_process and wire_process benchmarks.
  if (argc >= 2 && std::strcmp(argv[1], "--serve-bare") == 0) return bare_service_main();
  if (argc >= 3 && std::strcmp(argv[1], "--serve-wire") == 0) {
    try {
      const Exchange& x = exchange(argv[2]);
      // argv + 2: the exchange's name stands where the service arguments expect the program.
      return mushy::wire::run_service(
          argc - 2, argv + 2, "coupling_bench --serve-wire", canned_identity(x),
          [&x](const mushy::wire::ServiceArgs&) { return canned_handler(x); });
    } catch (const std::exception& e) {
      std::fprintf(stderr, "coupling_bench --serve-wire: %s\n", e.what());
      return 2;
    }
  }

  std::vector<std::string> defaults{"--benchmark_repetitions=5",
                                    "--benchmark_enable_random_interleaving=true",
                                    "--benchmark_min_time=0.2"};
  std::vector<char*> args = with_default_flags(argc, argv, defaults);
  int n = static_cast<int>(args.size()) - 1;
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  print_sizes();
  register_all();
  {
    CouplingReporter reporter("per_exchange", baseline, 1e6, "us",
                              benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
  }
  benchmark::Shutdown();
  wire_peers.clear();  // Shutdown to every service, then reap
  bare_peers.clear();
  std::error_code ec;
  std::filesystem::remove_all(log_dir(), ec);
  return 0;
}
