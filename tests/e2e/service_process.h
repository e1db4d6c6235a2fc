#pragma once
// A real service executable started as a child process, with a contract client talking to it;
// shut down (and waited for) at the end of the scope. The log goes to a scratch folder. Like a
// run's services, it is keyed: keys made for it and handed over on its stdin.
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "proto/wire/child_process.h"
#include "proto/wire/client.h"
#include "proto/wire/run_keys.h"
#include "run_command.h"

namespace mushy::e2e {

struct ServiceProcess {
  wire::RunKeys keys;
  wire::ChildProcess child;
  wire::Client client;
  // exe: the executable in the build's bin/; name: the client's name in messages; log_dir: the
  // scratch folder's name; state_dir: the service's --state-dir (empty: none).
  ServiceProcess(const std::string& exe, const std::string& name, const std::string& log_dir,
                 const std::filesystem::path& state_dir = {})
      : keys(wire::RunKeys::generate()),
        child(wire::ChildProcess::spawn((kBin / exe).string(), args(state_dir),
                                        scratch(log_dir) / (exe + ".log"), std::chrono::seconds(20),
                                        keys.service.text())),
        client(name, child.endpoint(), options(child, keys)) {}
  static std::vector<std::string> args(const std::filesystem::path& state_dir) {
    std::vector<std::string> a = {"--keys-stdin"};
    if (!state_dir.empty()) a.insert(a.end(), {"--state-dir", state_dir.string()});
    return a;
  }
  static wire::ClientOptions options(const wire::ChildProcess& c, const wire::RunKeys& k) {
    wire::ClientOptions o;
    o.peer_check = c.peer_check();
    o.keys = k.client;
    return o;
  }
  // One request, retried on a lost reply (every request these tests send is idempotent).
  v1::Envelope ask(const v1::Envelope& e) { return client.request(e, wire::Idempotent::kYes); }
  ~ServiceProcess() {
    try {
      client.shutdown();
      child.wait(std::chrono::seconds(5));
    } catch (...) {
    }
  }
};

}  // namespace mushy::e2e
