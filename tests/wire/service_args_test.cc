#include "proto/wire/service_args.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace mushy::wire {
namespace {

using namespace std::chrono_literals;

ServiceArgs parse(std::vector<std::string> args) {
  args.insert(args.begin(), "fem_service");
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  return parse_service_args(static_cast<int>(args.size()), argv.data());
}

std::string error_of(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(WireServiceArgs, Defaults) {
  const ServiceArgs args = parse({"--insecure"});
  EXPECT_EQ(args.bind, "tcp://127.0.0.1:*");
  EXPECT_EQ(args.heartbeat_interval, 500ms);
  EXPECT_EQ(args.max_message_bytes, std::size_t{256} << 20);
  EXPECT_FALSE(args.help);
}

TEST(WireServiceArgs, BothFlagForms) {
  const ServiceArgs args = parse(
      {"--bind", "tcp://0.0.0.0:5555", "--heartbeat-ms=20", "--max-message-mb", "3", "--help"});
  EXPECT_EQ(args.bind, "tcp://0.0.0.0:5555");
  EXPECT_EQ(args.heartbeat_interval, 20ms);
  EXPECT_EQ(args.max_message_bytes, std::size_t{3} << 20);
  EXPECT_TRUE(args.help);
  const ServerOptions options = args.server_options();
  EXPECT_EQ(options.heartbeat_interval, 20ms);
  EXPECT_EQ(options.max_message_bytes, std::size_t{3} << 20);
}

TEST(WireServiceArgs, UnknownFlagIsNamedWithTheAllowedOnes) {
  const std::string message = error_of({"--heartbeat", "5"});
  EXPECT_NE(message.find("unknown flag '--heartbeat'"), std::string::npos) << message;
  EXPECT_NE(message.find("--heartbeat-ms N"), std::string::npos) << message;
  EXPECT_NE(message.find("--bind ENDPOINT"), std::string::npos) << message;
}

TEST(WireServiceArgs, BadValuesAreRefused) {
  EXPECT_NE(error_of({"--heartbeat-ms", "0"}).find("integer in [1, 600000], got '0'"),
            std::string::npos);
  EXPECT_NE(error_of({"--heartbeat-ms=fast"}).find("got 'fast'"), std::string::npos);
  EXPECT_NE(error_of({"--max-message-mb"}).find("needs a value"), std::string::npos);
  EXPECT_NE(error_of({"stray"}).find("unexpected argument 'stray'"), std::string::npos);
  EXPECT_NE(error_of({"--bind="}).find("--bind needs an endpoint"), std::string::npos);
}

// Issue 17: a service obeys only its run. It starts only with keys, or with --insecure on an
// endpoint no other machine reaches.
TEST(WireServiceArgs, KeysAreRequiredAndInsecureStaysLocal) {
  EXPECT_NE(error_of({}).find("no keys given"), std::string::npos) << error_of({});
  EXPECT_NE(error_of({}).find("--keys FILE"), std::string::npos);
  EXPECT_NE(error_of({"--insecure", "--keys-stdin"}).find("more than one key flag"),
            std::string::npos);
  const std::string open = error_of({"--insecure", "--bind", "tcp://0.0.0.0:5556"});
  EXPECT_NE(open.find("may listen only on a loopback"), std::string::npos) << open;
  for (const char* remote : {"tcp://192.168.1.4:5556", "tcp://*:5556", "tcp://eth0:5556",
                             "tcp://127.evil.example:5556", "tcp://[::]:5556"})
    EXPECT_NE(error_of({"--insecure", "--bind", remote}).find("loopback"), std::string::npos)
        << remote;
  for (const char* local : {"tcp://127.0.0.1:*", "tcp://127.0.0.2:5556", "tcp://localhost:5556",
                            "tcp://[::1]:5556", "ipc:///tmp/mushy-dem", "inproc://dem"}) {
    EXPECT_TRUE(is_local_endpoint(local)) << local;
    EXPECT_TRUE(parse({"--insecure", "--bind", local}).insecure) << local;
  }
  const ServiceArgs keyed = parse({"--keys", "/some/service.keys", "--bind", "tcp://0.0.0.0:1"});
  EXPECT_EQ(keyed.keys_file, "/some/service.keys");
  EXPECT_TRUE(parse({"--keys-stdin", "--state-dir", "/tmp"}).keys_stdin);
  EXPECT_NE(error_of({"--insecure", "--state-dir="}).find("--state-dir needs a folder"),
            std::string::npos);
}

TEST(WireServiceArgs, UsageListsTheFlags) {
  const std::string usage = service_usage("dem_service");
  EXPECT_NE(usage.find("usage: dem_service"), std::string::npos);
  EXPECT_NE(usage.find("--max-message-mb"), std::string::npos);
}

}  // namespace
}  // namespace mushy::wire
