// Command line common to every service executable:
//   --bind ENDPOINT       where to listen (default tcp://127.0.0.1:*, a free port)
//   --heartbeat-ms N      heartbeat interval while a request is served (default 500)
//   --max-message-mb N    largest message accepted or sent (default 256)
//   --exit-with-parent    end when the parent dies (a child of an orchestrator that was killed
//                         must not linger; Linux PR_SET_PDEATHSIG)
//   --keys FILE           CURVE keys (run_keys.h): only the holder of the client key may connect
//   --keys-stdin          the same, read from standard input (how the orchestrator hands a
//                         child its run's keys: never on a command line or in the environment)
//   --insecure            no keys: anyone reaching the endpoint can command the service; allowed
//                         with a loopback, ipc:// or inproc:// endpoint only
//   --state-dir DIR       the folder state files are named in (state_folder.h); without it the
//                         service writes and reads no files
// One of --keys, --keys-stdin, --insecure is required.
//   --help
// Both "--flag value" and "--flag=value" are accepted.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "proto/wire/server.h"
#include "proto/wire/state_folder.h"

namespace mushy::wire {

struct ServiceArgs {
  std::string bind = "tcp://127.0.0.1:*";
  std::chrono::milliseconds heartbeat_interval{500};
  std::size_t max_message_bytes = kDefaultMaxMessageBytes;
  bool help = false;
  bool exit_with_parent = false;
  std::string keys_file;
  bool keys_stdin = false;
  bool insecure = false;
  std::string state_dir;
  std::optional<ServiceKeys> keys;  // filled by load_keys()

  // Reads the keys --keys or --keys-stdin names (stdin: at most 4 KiB). Throws
  // std::invalid_argument naming the flag and what is wrong.
  void load_keys();
  // The --state-dir folder, checked to be a directory (throws std::invalid_argument if not).
  StateFolder state_folder() const;

  // With exit_with_parent: ask the kernel for SIGTERM when the parent dies (and exit at once if
  // it already has).
  void apply_parent_death_signal() const;

  ServerOptions server_options() const;
};

// Throws std::invalid_argument naming the offending flag or value and what is allowed (and
// when no key flag is given, or --insecure with an endpoint others can reach).
ServiceArgs parse_service_args(int argc, char** argv);

// The --help text.
std::string service_usage(std::string_view program);

}  // namespace mushy::wire

namespace mushy::wire {
// True for an endpoint only this machine can reach: tcp:// on 127.x.x.x, localhost or [::1],
// ipc://, inproc://.
bool is_local_endpoint(std::string_view endpoint);
}  // namespace mushy::wire
