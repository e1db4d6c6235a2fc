#include "proto/wire/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <mutex>
#include <thread>

#include "proto/wire/errors.h"

extern char** environ;

namespace mushy::wire {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::string_view kAnnouncement = "MUSHY_ENDPOINT ";

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the log is best effort; the child must not stall on it
    }
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string last_log_lines(const std::filesystem::path& log_file, std::size_t count) {
  std::ifstream in(log_file);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (trim(line).empty()) continue;
    lines.push_back(line);
    if (lines.size() > count) lines.pop_front();
  }
  if (lines.empty()) return "the log " + log_file.string() + " is empty";
  std::string text = "last lines of " + log_file.string() + ":";
  for (const auto& line : lines) text += "\n  " + line;
  return text;
}

}  // namespace

struct ChildProcess::Impl {
  std::string executable;
  std::filesystem::path log_file;
  std::string endpoint;
  pid_t pid = -1;
  int stdout_fd = -1;  // read end of the child's stdout
  int log_fd = -1;     // the parent's append handle, for forwarded stdout
  int stop_read = -1;  // self-pipe that ends the forwarder
  int stop_write = -1;
  std::thread forwarder;
  mutable std::mutex mutex;
  mutable std::optional<std::string> reason;  // set once the child is reaped

  ~Impl() {
    kill_and_reap(std::chrono::milliseconds::zero());
    stop_forwarder();
    close_fd(stdout_fd);
    close_fd(log_fd);
    close_fd(stop_read);
    close_fd(stop_write);
  }

  std::optional<std::string> poll_reason() const {
    std::lock_guard lock(mutex);
    if (!reason && pid > 0) {
      int status = 0;
      const pid_t r = ::waitpid(pid, &status, WNOHANG);
      if (r == pid) {
        reason = describe_status(status);
      } else if (r < 0 && errno == ECHILD) {
        reason = "exited (reaped elsewhere, status unknown)";
      }
    }
    return reason;
  }

  void reap_blocking() const {
    std::lock_guard lock(mutex);
    if (reason || pid <= 0) return;
    int status = 0;
    pid_t r;
    do {
      r = ::waitpid(pid, &status, 0);
    } while (r < 0 && errno == EINTR);
    reason = r == pid ? describe_status(status) : "exited (reaped elsewhere, status unknown)";
  }

  std::optional<std::string> wait_for(std::chrono::milliseconds timeout) const {
    const auto deadline = Clock::now() + timeout;
    while (true) {
      if (auto r = poll_reason()) return r;
      if (Clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds{5});
    }
  }

  void kill_and_reap(std::chrono::milliseconds grace) {
    if (pid <= 0 || poll_reason()) return;
    if (grace > std::chrono::milliseconds::zero()) {
      ::kill(pid, SIGTERM);
      if (wait_for(grace)) return;
    }
    ::kill(pid, SIGKILL);
    reap_blocking();
  }

  // Called once the child is reaped: whatever it wrote is in the pipe; forward it and stop.
  void stop_forwarder() {
    if (!forwarder.joinable()) return;
    const char byte = 0;
    write_all(stop_write, &byte, 1);
    forwarder.join();
  }

  void forward() {
    char buffer[4096];
    pollfd fds[2] = {{stdout_fd, POLLIN, 0}, {stop_read, POLLIN, 0}};
    while (true) {
      if (::poll(fds, 2, -1) < 0) {
        if (errno == EINTR) continue;
        return;
      }
      if (fds[1].revents != 0) {
        // Bounded drain: a grandchild holding the pipe open must not keep us here.
        for (int i = 0; i < 256; ++i) {
          const ssize_t n = ::read(stdout_fd, buffer, sizeof buffer);
          if (n <= 0) break;
          write_all(log_fd, buffer, static_cast<std::size_t>(n));
        }
        return;
      }
      if (fds[0].revents != 0) {
        const ssize_t n = ::read(stdout_fd, buffer, sizeof buffer);
        if (n > 0) {
          write_all(log_fd, buffer, static_cast<std::size_t>(n));
        } else if (n == 0) {
          return;  // EOF: every writer closed stdout
        } else if (errno != EAGAIN && errno != EINTR) {
          return;
        }
      }
    }
  }

  // Reads what is available without blocking; false on EOF.
  bool read_available(std::string& pending) {
    char buffer[4096];
    while (true) {
      const ssize_t n = ::read(stdout_fd, buffer, sizeof buffer);
      if (n > 0) {
        pending.append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0) {
        return false;
      } else if (errno == EINTR) {
        continue;
      } else {
        return true;  // EAGAIN: nothing more for now
      }
    }
  }

  // Takes complete lines off `pending`; the endpoint line ends the search, others go to the log.
  bool find_endpoint(std::string& pending) {
    std::size_t newline;
    while ((newline = pending.find('\n')) != std::string::npos) {
      std::string line = pending.substr(0, newline);
      pending.erase(0, newline + 1);
      if (line.compare(0, kAnnouncement.size(), kAnnouncement) == 0) {
        endpoint = trim(line.substr(kAnnouncement.size()));
        if (!endpoint.empty()) return true;
      }
      line += '\n';
      write_all(log_fd, line.data(), line.size());
    }
    return false;
  }

  [[noreturn]] void fail(const std::string& what) {
    kill_and_reap(std::chrono::milliseconds::zero());
    throw SpawnError("'" + executable + "' " + what + "; " + last_log_lines(log_file, 10));
  }
};

ChildProcess::ChildProcess(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

ChildProcess::~ChildProcess() {
  if (impl_) terminate();
}

ChildProcess::ChildProcess(ChildProcess&&) noexcept = default;

ChildProcess& ChildProcess::operator=(ChildProcess&& other) noexcept {
  if (this != &other) {
    if (impl_) terminate();
    impl_ = std::move(other.impl_);
  }
  return *this;
}

std::string ChildProcess::describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::string text = "killed by signal " + std::to_string(sig);
    if (const char* abbrev = ::sigabbrev_np(sig)) text += std::string(" (SIG") + abbrev + ")";
    if (WCOREDUMP(status)) text += ", core dumped";
    return text;
  }
  return "stopped with wait status " + std::to_string(status);
}

ChildProcess ChildProcess::spawn(std::string executable, std::vector<std::string> args,
                                 std::filesystem::path log_file,
                                 std::chrono::milliseconds startup_timeout,
                                 const std::optional<std::string>& stdin_text) {
  auto impl = std::make_shared<Impl>();
  impl->executable = executable;
  impl->log_file = log_file;

  std::error_code ec;
  if (log_file.has_parent_path()) std::filesystem::create_directories(log_file.parent_path(), ec);
  impl->log_fd = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (impl->log_fd < 0) {
    throw SpawnError("cannot start '" + executable + "': cannot open its log file " +
                     log_file.string() + ": " + std::strerror(errno));
  }
  int out[2];
  int stop[2];
  if (::pipe2(out, O_CLOEXEC) != 0) {
    throw SpawnError("cannot start '" + executable + "': pipe: " + std::strerror(errno));
  }
  impl->stdout_fd = out[0];
  if (::pipe2(stop, O_CLOEXEC) != 0) {
    ::close(out[1]);
    throw SpawnError("cannot start '" + executable + "': pipe: " + std::strerror(errno));
  }
  impl->stop_read = stop[0];
  impl->stop_write = stop[1];
  int in[2] = {-1, -1};
  if (stdin_text && ::pipe2(in, O_CLOEXEC) != 0) {
    ::close(out[1]);
    throw SpawnError("cannot start '" + executable + "': pipe: " + std::strerror(errno));
  }
  ::fcntl(impl->stdout_fd, F_SETFL, ::fcntl(impl->stdout_fd, F_GETFL) | O_NONBLOCK);

  // posix_spawn (vfork-like in glibc) is safe in a multithreaded parent, unlike fork + malloc.
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdin_text)
    posix_spawn_file_actions_adddup2(&actions, in[0], 0);
  else
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, impl->log_fd, 2);
  // The child starts with default dispositions and no blocked signals, whatever the parent
  // uses, so SIGTERM from terminate() always works.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  for (int sig : {SIGTERM, SIGINT, SIGPIPE, SIGHUP, SIGCHLD}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  argv.push_back(executable.data());
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc =
      ::posix_spawnp(&pid, executable.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(out[1]);
  if (stdin_text) {
    // Small (a few hundred bytes, below the pipe's buffer): written whole without blocking, and
    // while our read end is still open, so no SIGPIPE even if the child died at once.
    if (rc == 0) {
      std::size_t done = 0;
      while (done < stdin_text->size()) {
        const ssize_t n = ::write(in[1], stdin_text->data() + done, stdin_text->size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
      }
    }
    ::close(in[1]);
    ::close(in[0]);
  }
  if (rc != 0) {
    throw SpawnError("cannot start '" + executable + "': " + std::strerror(rc));
  }
  impl->pid = pid;

  const auto deadline = Clock::now() + startup_timeout;
  std::string pending;
  while (true) {
    const bool open = impl->read_available(pending);
    if (impl->find_endpoint(pending)) break;
    if (!open) {
      // stdout closed without the line: wait (within the timeout) to tell how it ended.
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (auto reason = impl->wait_for(std::max(left, std::chrono::milliseconds{200}))) {
        impl->fail(*reason + " before announcing its endpoint");
      }
      impl->fail("closed its stdout without announcing its endpoint; killed it");
    }
    if (auto reason = impl->poll_reason()) {
      // It may have announced just before exiting: read everything that is left first.
      impl->read_available(pending);
      pending += '\n';
      if (impl->find_endpoint(pending)) break;
      impl->fail(*reason + " before announcing its endpoint");
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left <= std::chrono::milliseconds::zero()) {
      impl->fail(
          "did not announce its endpoint (a line 'MUSHY_ENDPOINT <endpoint>' on stdout) within " +
          std::to_string(startup_timeout.count()) + " ms; killed it");
    }
    pollfd fd{impl->stdout_fd, POLLIN, 0};
    ::poll(&fd, 1, static_cast<int>(std::min(left, std::chrono::milliseconds{50}).count()));
  }
  write_all(impl->log_fd, pending.data(), pending.size());
  Impl* raw = impl.get();
  impl->forwarder = std::thread([raw] { raw->forward(); });
  return ChildProcess(std::move(impl));
}

int ChildProcess::pid() const {
  return impl_->pid;
}
const std::string& ChildProcess::endpoint() const {
  return impl_->endpoint;
}
const std::string& ChildProcess::executable() const {
  return impl_->executable;
}
const std::filesystem::path& ChildProcess::log_file() const {
  return impl_->log_file;
}

std::optional<std::string> ChildProcess::exit_reason() const {
  return impl_->poll_reason();
}

std::optional<std::string> ChildProcess::wait(std::chrono::milliseconds timeout) const {
  return impl_->wait_for(timeout);
}

std::string ChildProcess::terminate(std::chrono::milliseconds grace) {
  impl_->kill_and_reap(grace);
  impl_->stop_forwarder();
  return impl_->poll_reason().value_or("still running");
}

std::function<std::optional<std::string>()> ChildProcess::peer_check() const {
  std::shared_ptr<const Impl> impl = impl_;
  return [impl] { return impl->poll_reason(); };
}

}  // namespace mushy::wire
