#pragma once
// A real service executable started as a child process, with a contract client talking to it;
// shut down (and waited for) at the end of the scope. The log goes to a scratch folder.
#include <chrono>
#include <string>

#include "proto/wire/child_process.h"
#include "proto/wire/client.h"
#include "run_command.h"

namespace mushy::e2e {

struct ServiceProcess {
  wire::ChildProcess child;
  wire::Client client;
  // exe: the executable in the build's bin/; name: the client's name in messages; log_dir: the
  // scratch folder's name.
  ServiceProcess(const std::string& exe, const std::string& name, const std::string& log_dir)
      : child(wire::ChildProcess::spawn((kBin / exe).string(), {},
                                        scratch(log_dir) / (exe + ".log"),
                                        std::chrono::seconds(20))),
        client(name, child.endpoint(), options(child)) {}
  static wire::ClientOptions options(const wire::ChildProcess& c) {
    wire::ClientOptions o;
    o.peer_check = c.peer_check();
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
