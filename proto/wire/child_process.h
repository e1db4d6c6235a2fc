// A service started as a child process: its stdout carries the "MUSHY_ENDPOINT <endpoint>"
// line (Server::announce), everything else it writes goes to a log file.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mushy::wire {

class ChildProcess {
 public:
  // Starts `executable` (looked up in PATH when it has no '/') with `args`, stdin from
  // /dev/null (or a pipe carrying stdin_text, then closed: how a child gets its keys), stderr
  // appended to log_file (parent folders are created), stdout piped back. Waits up to
  // startup_timeout for the MUSHY_ENDPOINT line; stdout lines before and after it are forwarded
  // into the log by a reader thread. Throws SpawnError naming the executable (with its exit status
  // and the last lines of the log when it died first).
  static ChildProcess spawn(std::string executable, std::vector<std::string> args,
                            std::filesystem::path log_file,
                            std::chrono::milliseconds startup_timeout,
                            const std::optional<std::string>& stdin_text = std::nullopt);

  // Terminates (SIGTERM, SIGKILL after 2 s) and reaps the child if still running.
  ~ChildProcess();
  ChildProcess(ChildProcess&&) noexcept;
  ChildProcess& operator=(ChildProcess&&) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int pid() const;
  const std::string& endpoint() const;
  const std::string& executable() const;
  const std::filesystem::path& log_file() const;

  // Non-blocking: nullopt while running, else "exited with status 3" / "killed by signal 9
  // (SIGKILL)". Thread-safe.
  std::optional<std::string> exit_reason() const;
  // Waits up to timeout for the child to exit by itself; its exit_reason() or nullopt.
  std::optional<std::string> wait(std::chrono::milliseconds timeout) const;
  // SIGTERM, then SIGKILL after grace; reaps; stops the log forwarder. Returns exit_reason().
  std::string terminate(std::chrono::milliseconds grace = std::chrono::milliseconds{2000});

  // For ClientOptions::peer_check; stays valid after this object is moved or destroyed.
  std::function<std::optional<std::string>()> peer_check() const;

  // "exited with status 3" / "killed by signal 9 (SIGKILL)" for a waitpid status.
  static std::string describe_status(int status);

 private:
  struct Impl;
  explicit ChildProcess(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

}  // namespace mushy::wire
