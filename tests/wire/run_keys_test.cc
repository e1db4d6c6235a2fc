#include "proto/wire/run_keys.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "proto/wire/errors.h"
#include "proto/wire/state_folder.h"

namespace mushy::wire {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mushy_wire_keys_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(WireRunKeys, TwoRunsNeverShareKeysAndTheHalvesMatch) {
  const RunKeys a = RunKeys::generate(), b = RunKeys::generate();
  EXPECT_NE(a.service.server_secret, b.service.server_secret);
  EXPECT_NE(a.client.client_secret, b.client.client_secret);
  EXPECT_EQ(a.service.server_public(), a.client.server_public);
  EXPECT_EQ(a.service.client_public, a.client.client_public);
  EXPECT_EQ(decode_key(a.client.server_public, "k").size(), 32u);
}

TEST(WireRunKeys, KeyFilesRoundTripPrivatelyAndBadOnesAreNamed) {
  const auto dir = fresh_dir("files");
  const RunKeys k = RunKeys::generate();
  write_key_file(dir / "service.keys", k.service.text());
  write_key_file(dir / "client.keys", k.client.text());
  EXPECT_EQ(
      std::filesystem::status(dir / "service.keys").permissions() & std::filesystem::perms::all,
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const ServiceKeys s = read_service_keys(dir / "service.keys");
  EXPECT_EQ(s.server_secret, k.service.server_secret);
  EXPECT_EQ(s.client_public, k.service.client_public);
  const ClientKeys c = read_client_keys(dir / "client.keys");
  EXPECT_EQ(c.client_secret, k.client.client_secret);
  // Never overwritten; a file others can read is refused.
  EXPECT_NE(error_of([&] { write_key_file(dir / "service.keys", "x"); }).find("cannot create"),
            std::string::npos);
  std::filesystem::permissions(dir / "client.keys", std::filesystem::perms::group_read,
                               std::filesystem::perm_options::add);
  EXPECT_NE(error_of([&] { read_client_keys(dir / "client.keys"); }).find("chmod 600"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_service_keys(dir / "missing.keys"); }).find("missing.keys"),
            std::string::npos);
  // The text: each mistake named with its line.
  EXPECT_NE(error_of([&] {
              parse_service_keys("server-secret abc\n", "f");
            }).find("f line 1: 'server-secret' is not a CURVE key"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_service_keys("colour blue\n", "f");
            }).find("unknown name 'colour'; allowed: server-secret, client-public"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              parse_service_keys("server-secret " + k.service.server_secret, "f");
            }).find("f has no 'client-public'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_client_keys(k.service.text(), "f"); }).find("unknown name"),
            std::string::npos);
  // '#' is a Z85 character: inside a key it is no comment (a run failed on such a key).
  const std::string hashed = "a#" + std::string(38, 'b');
  const ServiceKeys h = parse_service_keys(
      "# comment line\nserver-secret " + hashed + "\n  client-public " + hashed + "\n", "f");
  EXPECT_EQ(h.server_secret, hashed);
  EXPECT_EQ(h.client_public, hashed);
}

TEST(WireStateFolder, NamesResolveInsideAndNothingElseDoes) {
  const StateFolder folder("/runs/a");
  EXPECT_EQ(folder.resolve("dem_state_0.bin", "f"),
            std::filesystem::path("/runs/a/dem_state_0.bin"));
  EXPECT_EQ(folder.resolve("sub/x.state", "f"), std::filesystem::path("/runs/a/sub/x.state"));
  for (const std::string& bad :
       std::vector<std::string>{"", "/etc/passwd", "..", "../x", "a/../../x", "a//b", "./a", "a/",
                                "x y", "x\n", std::string(256, 'a')}) {
    try {
      (void)folder.resolve(bad, "save_state.file");
      ADD_FAILURE() << "resolved '" << bad << "'";
    } catch (const ServiceError& e) {
      EXPECT_EQ(e.code(), v1::ERROR_CODE_BAD_REQUEST);
      EXPECT_NE(std::string(e.what()).find("save_state.file"), std::string::npos) << e.what();
    }
  }
  EXPECT_NE(error_of([] { (void)StateFolder().resolve("x", "f"); }).find("without --state-dir"),
            std::string::npos);
}

}  // namespace
}  // namespace mushy::wire
