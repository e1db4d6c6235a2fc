#include "proto/wire/child_process.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "proto/wire/client.h"
#include "proto/wire/errors.h"

namespace mushy::wire {
namespace {

using namespace std::chrono_literals;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::filesystem::path log_dir() {
  return std::filesystem::temp_directory_path() / ("mushy-wire-test-" + std::to_string(::getpid()));
}

// Removes the test logs when the test program ends.
class RemoveLogs : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(log_dir(), ignored);
  }
};
[[maybe_unused]] const auto* const kRemoveLogs =
    ::testing::AddGlobalTestEnvironment(new RemoveLogs);

std::filesystem::path log_path(const std::string& name) {
  const auto path = log_dir() / (name + ".log");
  std::filesystem::remove(path);
  return path;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

ChildProcess shell(const std::string& script, const std::string& log_name,
                   std::chrono::milliseconds timeout = 5s) {
  return ChildProcess::spawn("/bin/sh", {"-c", script}, log_path(log_name), timeout);
}

v1::Envelope fem_advance(uint32_t increment) {
  v1::Envelope envelope;
  envelope.mutable_fem_advance()->set_increment(increment);
  return envelope;
}

ClientOptions watching(const ChildProcess& child) {
  ClientOptions options;
  options.liveness = 10s;  // far above the test's run time: only peer_check can end it early
  options.poll_tick = 10ms;
  options.peer_check = child.peer_check();
  return options;
}

TEST(WireChildProcess, ReadsTheEndpointAndLogsEverythingElse) {
  ChildProcess child = shell(
      "echo before; echo 'MUSHY_ENDPOINT tcp://127.0.0.1:5'; echo after; echo oops >&2; "
      "exec sleep 30",
      "announce");
  EXPECT_EQ(child.endpoint(), "tcp://127.0.0.1:5");
  EXPECT_GT(child.pid(), 0);
  EXPECT_FALSE(child.exit_reason().has_value());
  EXPECT_FALSE(child.wait(50ms).has_value());
  const std::string reason = child.terminate(1s);
  EXPECT_TRUE(contains(reason, "killed by signal 15 (SIGTERM)")) << reason;
  const std::string log = read_file(child.log_file());
  EXPECT_TRUE(contains(log, "before\n")) << log;
  EXPECT_TRUE(contains(log, "after\n")) << log;
  EXPECT_TRUE(contains(log, "oops\n")) << log;
  EXPECT_FALSE(contains(log, "MUSHY_ENDPOINT")) << log;
}

TEST(WireChildProcess, ExitedChildIsReportedByPeerCheck) {
  ChildProcess child = shell("echo 'MUSHY_ENDPOINT tcp://127.0.0.1:1'; exit 3", "exit3");
  Client client("fem_service", child.endpoint(), watching(child));
  try {
    client.request(fem_advance(1), Idempotent::kYes);
    FAIL() << "a dead child answered";
  } catch (const PeerLost& e) {
    EXPECT_TRUE(contains(
        e.what(), "fem_service exited with status 3 while serving 'fem_advance' (sequence 1)"))
        << e.what();
  }
}

TEST(WireChildProcess, KilledChildIsReportedByPeerCheck) {
  ChildProcess child = shell("echo 'MUSHY_ENDPOINT tcp://127.0.0.1:1'; kill -9 $$", "kill9");
  Client client("dem_service", child.endpoint(), watching(child));
  try {
    client.request(fem_advance(1), Idempotent::kYes);
    FAIL() << "a dead child answered";
  } catch (const PeerLost& e) {
    EXPECT_TRUE(contains(e.what(), "dem_service killed by signal 9 (SIGKILL) while serving"))
        << e.what();
  }
}

TEST(WireChildProcess, DeathBeforeAnnouncingIsAClearSpawnError) {
  try {
    shell("echo 'cannot read the case file' >&2; exit 4", "early");
    FAIL() << "spawn succeeded";
  } catch (const SpawnError& e) {
    EXPECT_TRUE(contains(e.what(), "'/bin/sh' exited with status 4 before announcing")) << e.what();
    EXPECT_TRUE(contains(e.what(), "cannot read the case file")) << e.what();
  }
}

TEST(WireChildProcess, SilentChildTimesOut) {
  try {
    shell("exec sleep 30", "silent", 300ms);
    FAIL() << "spawn succeeded";
  } catch (const SpawnError& e) {
    EXPECT_TRUE(contains(e.what(), "did not announce its endpoint")) << e.what();
    EXPECT_TRUE(contains(e.what(), "within 300 ms")) << e.what();
  }
}

TEST(WireChildProcess, MissingExecutableIsNamed) {
  try {
    ChildProcess::spawn("/nonexistent/fem_service", {}, log_path("missing"), 1s);
    FAIL() << "spawn succeeded";
  } catch (const SpawnError& e) {
    EXPECT_TRUE(contains(e.what(), "cannot start '/nonexistent/fem_service'")) << e.what();
  }
}

TEST(WireChildProcess, EchoServiceEndToEnd) {
  ChildProcess child = ChildProcess::spawn(
      WIRE_ECHO_SERVICE, {"--insecure", "--heartbeat-ms", "50"}, log_path("echo"), 10s);
  Client client("echo_service", child.endpoint(), watching(child));
  const v1::HelloReply hello = client.hello(v1::ROLE_FEM);
  EXPECT_EQ(hello.pid(), child.pid());
  EXPECT_EQ(hello.backend(), "echo");
  EXPECT_EQ(client.request(fem_advance(3), Idempotent::kYes).interface_state().increment(), 3u);
  client.shutdown();
  const auto reason = child.wait(10s);
  ASSERT_TRUE(reason.has_value());
  EXPECT_EQ(*reason, "exited with status 0");
  child.terminate();
  EXPECT_TRUE(contains(read_file(child.log_file()), "echo_service: shut down"));
}

TEST(WireChildProcess, EchoServiceCrashNamesTheRequest) {
  ChildProcess child =
      ChildProcess::spawn(WIRE_ECHO_SERVICE, {"--insecure"}, log_path("crash"), 10s);
  Client client("echo_service", child.endpoint(), watching(child));
  client.hello(v1::ROLE_FEM);
  try {
    client.request(fem_advance(666), Idempotent::kYes);
    FAIL() << "the crashing request answered";
  } catch (const PeerLost& e) {
    EXPECT_TRUE(contains(e.what(),
                         "echo_service killed by signal 6 (SIGABRT) while serving 'fem_advance' "
                         "(sequence 2)"))
        << e.what();
  }
}

TEST(WireChildProcess, ServiceWithBadFlagFailsToSpawnWithItsMessage) {
  try {
    ChildProcess::spawn(WIRE_ECHO_SERVICE, {"--frobnicate"}, log_path("badflag"), 10s);
    FAIL() << "spawn succeeded";
  } catch (const SpawnError& e) {
    EXPECT_TRUE(contains(e.what(), "exited with status 2 before announcing")) << e.what();
    EXPECT_TRUE(contains(e.what(), "unknown flag '--frobnicate'")) << e.what();
  }
}

std::size_t open_fds() {
  std::size_t count = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator("/proc/self/fd")) {
    ++count;
  }
  return count;
}

TEST(WireChildProcess, LeavesNoFileDescriptorsBehind) {
  const std::size_t before = open_fds();
  {
    ChildProcess child =
        ChildProcess::spawn(WIRE_ECHO_SERVICE, {"--insecure"}, log_path("fds"), 10s);
    Client client("echo_service", child.endpoint(), watching(child));
    client.hello(v1::ROLE_FEM);
    client.shutdown();
  }
  EXPECT_THROW(shell("exit 1", "fds-early"), SpawnError);
  EXPECT_THROW(shell("exec sleep 30", "fds-silent", 100ms), SpawnError);
  EXPECT_EQ(open_fds(), before);
}

}  // namespace
}  // namespace mushy::wire
