// Command line common to every service executable:
//   --bind ENDPOINT       where to listen (default tcp://127.0.0.1:*, a free port)
//   --heartbeat-ms N      heartbeat interval while a request is served (default 500)
//   --max-message-mb N    largest message accepted or sent (default 256)
//   --exit-with-parent    end when the parent dies (a child of an orchestrator that was killed
//                         must not linger; Linux PR_SET_PDEATHSIG)
//   --help
// Both "--flag value" and "--flag=value" are accepted.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

#include "proto/wire/server.h"

namespace mushy::wire {

struct ServiceArgs {
  std::string bind = "tcp://127.0.0.1:*";
  std::chrono::milliseconds heartbeat_interval{500};
  std::size_t max_message_bytes = kDefaultMaxMessageBytes;
  bool help = false;
  bool exit_with_parent = false;

  // With exit_with_parent: ask the kernel for SIGTERM when the parent dies (and exit at once if
  // it already has).
  void apply_parent_death_signal() const;

  ServerOptions server_options() const;
};

// Throws std::invalid_argument naming the offending flag or value and what is allowed.
ServiceArgs parse_service_args(int argc, char** argv);

// The --help text.
std::string service_usage(std::string_view program);

}  // namespace mushy::wire
