#include "proto/wire/run_keys.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zmq.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "proto/wire/errors.h"

namespace mushy::wire {

namespace {

constexpr std::size_t kZ85KeyLength = 40;
constexpr std::string_view kZ85Alphabet =
    "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.-:+=^!/*?&<>()[]{}@%$#";
constexpr std::uintmax_t kMaxKeyFileBytes = 4096;

bool is_z85_key(std::string_view s) {
  if (s.size() != kZ85KeyLength) return false;
  for (const char c : s)
    if (kZ85Alphabet.find(c) == std::string_view::npos) return false;
  return true;
}

// "name value" lines into a map; every name must be one of `allowed`, each once, all present.
std::map<std::string, std::string> parse_lines(std::string_view text, std::string_view source,
                                               const std::vector<std::string>& allowed) {
  std::string names;
  for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
  std::map<std::string, std::string> out;
  std::istringstream in{std::string(text)};
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = std::string(source) + " line " + std::to_string(number);
    // A comment is a whole line: '#' is a Z85 character, so it may sit inside a key.
    std::istringstream words(line);
    std::string name, value, extra;
    if (!(words >> name) || name.front() == '#') continue;
    if (!(words >> value) || (words >> extra))
      throw std::invalid_argument(where + ": expected 'name key', two words");
    bool known = false;
    for (const auto& a : allowed) known = known || a == name;
    if (!known)
      throw std::invalid_argument(where + ": unknown name '" + name + "'; allowed: " + names);
    if (out.count(name)) throw std::invalid_argument(where + ": '" + name + "' given twice");
    if (!is_z85_key(value))
      throw std::invalid_argument(where + ": '" + name +
                                  "' is not a CURVE key (40 characters of Z85 text)");
    out[name] = value;
  }
  for (const auto& a : allowed)
    if (!out.count(a))
      throw std::invalid_argument(std::string(source) + " has no '" + a + "'; it needs " + names);
  return out;
}

std::string read_private_file(const std::filesystem::path& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    throw std::invalid_argument("key file '" + file.string() + "': " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw std::invalid_argument("key file '" + file.string() + "' is not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO))
    throw std::invalid_argument("key file '" + file.string() +
                                "' is readable or writable by group or others; it holds a "
                                "secret key: chmod 600 it");
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxKeyFileBytes)
    throw std::invalid_argument("key file '" + file.string() + "' is over 4 KiB: not a key file");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::invalid_argument("key file '" + file.string() + "' cannot be read");
  return text.str();
}

}  // namespace

std::string decode_key(std::string_view z85, std::string_view what) {
  if (!is_z85_key(z85))
    throw std::invalid_argument(std::string(what) +
                                " is not a CURVE key (40 characters of Z85 text)");
  const std::string text(z85);
  std::array<std::uint8_t, 32> bytes{};
  if (zmq_z85_decode(bytes.data(), text.c_str()) == nullptr)
    throw std::invalid_argument(std::string(what) + " is not valid Z85");
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::string ServiceKeys::server_public() const {
  std::array<char, kZ85KeyLength + 1> pub{};
  if (zmq_curve_public(pub.data(), server_secret.c_str()) != 0)
    throw WireError("cannot derive the public key of the server secret key");
  return pub.data();
}

std::string ServiceKeys::text() const {
  return "# mushy service keys: keep this file private (mode 600)\nserver-secret " + server_secret +
         "\nclient-public " + client_public + "\n";
}

std::string ClientKeys::text() const {
  return "# mushy client keys: keep this file private (mode 600)\nserver-public " + server_public +
         "\nclient-public " + client_public + "\nclient-secret " + client_secret + "\n";
}

RunKeys RunKeys::generate() {
  if (!zmq_has("curve"))
    throw WireError("this libzmq was built without CURVE security: services cannot be keyed");
  std::array<char, kZ85KeyLength + 1> server_pub{}, server_sec{}, client_pub{}, client_sec{};
  if (zmq_curve_keypair(server_pub.data(), server_sec.data()) != 0 ||
      zmq_curve_keypair(client_pub.data(), client_sec.data()) != 0)
    throw WireError(std::string("cannot make CURVE keys: ") + zmq_strerror(zmq_errno()));
  RunKeys k;
  k.service = {server_sec.data(), client_pub.data()};
  k.client = {server_pub.data(), client_pub.data(), client_sec.data()};
  return k;
}

ServiceKeys parse_service_keys(std::string_view text, std::string_view source) {
  auto m = parse_lines(text, source, {"server-secret", "client-public"});
  return {m["server-secret"], m["client-public"]};
}

ClientKeys parse_client_keys(std::string_view text, std::string_view source) {
  auto m = parse_lines(text, source, {"server-public", "client-public", "client-secret"});
  return {m["server-public"], m["client-public"], m["client-secret"]};
}

ServiceKeys read_service_keys(const std::filesystem::path& file) {
  return parse_service_keys(read_private_file(file), "key file '" + file.string() + "'");
}

ClientKeys read_client_keys(const std::filesystem::path& file) {
  return parse_client_keys(read_private_file(file), "key file '" + file.string() + "'");
}

void write_key_file(const std::filesystem::path& file, const std::string& text) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    throw std::invalid_argument("cannot create key file '" + file.string() +
                                "': " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw std::invalid_argument("cannot write key file '" + file.string() + "': " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0)
    throw std::invalid_argument("cannot write key file '" + file.string() +
                                "': " + std::strerror(errno));
}

}  // namespace mushy::wire
