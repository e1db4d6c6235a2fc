#include "orchestrator/service_handle.h"

#include <unistd.h>

#include <array>

#include "proto/wire/errors.h"

namespace mushy::orchestrator {

std::filesystem::path executable_dir() {
  std::array<char, 4096> buf{};
  const ssize_t n = readlink("/proc/self/exe", buf.data(), buf.size() - 1);
  if (n <= 0) return std::filesystem::current_path();
  return std::filesystem::path(std::string(buf.data(), static_cast<std::size_t>(n))).parent_path();
}

ServiceHandle::ServiceHandle(std::string name, v1::Role role, const ServiceLocation& where,
                             const std::string& default_executable,
                             const std::filesystem::path& log_file,
                             const TransportSettings& transport,
                             const std::filesystem::path& state_dir)
    : name_(std::move(name)) {
  wire::ClientOptions options;
  options.liveness = transport.liveness;
  options.retries = static_cast<unsigned>(transport.retries);
  options.max_message_bytes = transport.max_message_size;
  std::string endpoint;
  if (where.endpoint) {
    endpoint = *where.endpoint;
    if (where.keys) options.keys = wire::read_client_keys(*where.keys);
  } else {
    const std::string exe = where.executable ? *where.executable : default_executable;
    const auto mib = std::max<std::size_t>(1, transport.max_message_size >> 20);
    // Keys made for this run and this service alone, handed over on the child's stdin: only
    // this orchestrator can command it.
    const wire::RunKeys keys = wire::RunKeys::generate();
    options.keys = keys.client;
    std::vector<std::string> args = {"--bind",
                                     "tcp://127.0.0.1:*",
                                     "--heartbeat-ms",
                                     std::to_string(transport.heartbeat.count()),
                                     "--max-message-mb",
                                     std::to_string(mib),
                                     "--exit-with-parent",
                                     "--keys-stdin"};
    if (!state_dir.empty()) {
      args.push_back("--state-dir");
      args.push_back(state_dir.string());
    }
    child_ = wire::ChildProcess::spawn(exe, std::move(args), log_file, transport.startup_timeout,
                                       keys.service.text());
    endpoint = child_->endpoint();
    options.peer_check = child_->peer_check();
  }
  client_ = std::make_unique<wire::Client>(name_, endpoint, options);
  try {
    hello_ = client_->hello(role);
  } catch (const wire::PeerLost& e) {
    if (!where.endpoint) throw;
    // A keyed service refuses other keys at the handshake, which looks like silence here.
    const std::string section = name_.substr(0, name_.find('_'));
    throw wire::PeerLost(std::string(e.what()) + "; a service started with --keys answers only " +
                         "the client holding its client.keys: check " + section + ".keys");
  }
}

ServiceHandle::~ServiceHandle() {
  try {
    stop();
  } catch (...) {
    // Destruction on an error path: the child is terminated by its own destructor.
  }
}

std::string ServiceHandle::describe() const {
  std::string s =
      name_ + " (backend " + hello_.backend() + ", pid " + std::to_string(hello_.pid()) + ")";
  if (child_)
    s += " started from " + child_->executable() + ", log " + child_->log_file().string();
  else
    s += " at " + client_->endpoint();
  return s;
}

void ServiceHandle::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (child_ && child_->exit_reason()) return;  // already gone: nothing to ask
  if (client_->lost()) {
    // Found silent (hung, stopped): a Shutdown would wait out liveness × attempts again and a
    // stopped process ignores SIGTERM, so the run ends within one liveness of the verdict.
    if (child_) child_->terminate(std::chrono::milliseconds::zero());
    return;
  }
  try {
    client_->shutdown();
  } catch (const std::exception&) {
    // A service that cannot answer Shutdown is terminated below.
  }
  if (child_ && !child_->wait(std::chrono::milliseconds{3000})) child_->terminate();
}

}  // namespace mushy::orchestrator
