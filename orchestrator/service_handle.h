#pragma once
// One service of a run, however it is reached: a child process the orchestrator starts (and
// watches), or an endpoint of a process started elsewhere. Either way the run talks to it
// through a wire::Client after a checked handshake.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/setup/case_setup.h"
#include "proto/wire/child_process.h"
#include "proto/wire/client.h"

namespace mushy::orchestrator {

class ServiceHandle {
 public:
  // name: "fem_service" / "dem_service"; default_executable is used when the location names
  // neither an executable nor an endpoint. Logs of a child go to log_file; a child's state
  // files are named in state_dir (empty: none). A child gets keys made for it; an endpoint is
  // reached with the location's key file, if any.
  ServiceHandle(std::string name, v1::Role role, const ServiceLocation& where,
                const std::string& default_executable, const std::filesystem::path& log_file,
                const TransportSettings& transport, const std::filesystem::path& state_dir = {});
  ~ServiceHandle();

  wire::Client& client() { return *client_; }
  const v1::HelloReply& hello() const { return hello_; }
  const std::string& name() const { return name_; }
  // "started pid 1234 from /path (log: …)" or "connected to tcp://…".
  std::string describe() const;
  // Shutdown, then reap the child (terminating it if it does not exit).
  void stop();

 private:
  std::string name_;
  std::optional<wire::ChildProcess> child_;
  std::unique_ptr<wire::Client> client_;
  v1::HelloReply hello_;
  bool stopped_ = false;
};

// The directory of the running orchestrator executable (where the services are built too).
std::filesystem::path executable_dir();

}  // namespace mushy::orchestrator
