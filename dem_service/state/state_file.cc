#include "dem_service/state/state_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace mushy::dem {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the state file stores raw little-endian numbers");

constexpr char kMagic[8] = {'M', 'U', 'S', 'H', 'Y', 'D', 'E', 'M'};
constexpr std::size_t kHeader = sizeof kMagic + sizeof(std::uint32_t) + sizeof(std::uint64_t);
// Far above any engine's state (a million grains take ~0.2 GB): a header announcing more is
// corrupted, whatever the file (a pipe, a device) claims to hold.
constexpr std::uint64_t kMaxPayload = std::uint64_t{16} << 30;

std::uint64_t fnv1a(std::string_view data) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

[[noreturn]] void fail_file(const std::string& path, const std::string& message) {
  throw std::invalid_argument("state file '" + path + "': " + message);
}

// Bytes of the file as they may appear in a message (valid UTF-8): printable ASCII as is, any
// other byte as \xNN, at most 80 of them.
std::string printable(std::string_view raw) {
  std::string s;
  for (const unsigned char c : raw.substr(0, 80)) {
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      s += hex;
    }
  }
  return raw.size() > 80 ? s + "..." : s;
}

std::string errno_text() {
  return std::strerror(errno);
}

template <class T>
T load(const std::string& bytes, std::size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

}  // namespace

// ---------------------------------------------------------------- writer

void StateWriter::raw(const void* data, std::size_t n) {
  if (n > 0) payload_.append(static_cast<const char*>(data), n);
}

void StateWriter::begin_section(const std::string& name) {
  if (open_ != std::string::npos)
    throw std::logic_error("state file: section '" + name + "' begun inside another");
  put_string(name);
  open_ = payload_.size();
  put_u64(0);  // patched by end_section()
}

void StateWriter::end_section() {
  if (open_ == std::string::npos) throw std::logic_error("state file: no section to end");
  const std::uint64_t n = payload_.size() - open_ - sizeof(std::uint64_t);
  std::memcpy(payload_.data() + open_, &n, sizeof n);
  open_ = std::string::npos;
}

void StateWriter::put_u64(std::uint64_t v) {
  raw(&v, sizeof v);
}
void StateWriter::put_f64(double v) {
  raw(&v, sizeof v);
}
void StateWriter::put_bool(bool v) {
  const std::uint8_t b = v ? 1 : 0;
  raw(&b, 1);
}
void StateWriter::put_string(std::string_view s) {
  put_u64(s.size());
  raw(s.data(), s.size());
}
void StateWriter::put_doubles(const std::vector<double>& v) {
  put_u64(v.size());
  raw(v.data(), v.size() * sizeof(double));
}
void StateWriter::put_vec2s(const std::vector<Vec2>& v) {
  put_u64(v.size());
  for (const Vec2 p : v) {
    put_f64(p.x);
    put_f64(p.y);
  }
}
void StateWriter::put_ints(const std::vector<int>& v) {
  static_assert(sizeof(int) == 4);
  put_u64(v.size());
  raw(v.data(), v.size() * sizeof(int));
}

std::string StateWriter::bytes() const {
  if (open_ != std::string::npos) throw std::logic_error("state file: a section is still open");
  std::string out(kMagic, sizeof kMagic);
  const std::uint32_t version = kStateFileVersion;
  const std::uint64_t size = payload_.size(), sum = fnv1a(payload_);
  out.append(reinterpret_cast<const char*>(&version), sizeof version);
  out.append(reinterpret_cast<const char*>(&size), sizeof size);
  out += payload_;
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

void StateWriter::write_file(const std::string& path) const {
  const std::string data = bytes();
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_file(path, "cannot create " + tmp + ": " + errno_text());
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      std::remove(tmp.c_str());
      fail_file(path, "cannot write " + tmp + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  // On disk before the rename, so the new name never points at unwritten blocks.
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    fail_file(path, "cannot flush " + tmp + ": " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    std::remove(tmp.c_str());
    fail_file(path, "cannot rename " + tmp + " to it: " + why);
  }
}

// ---------------------------------------------------------------- reader

void StateReader::fail(const std::string& message) const {
  fail_file(path_, "section " + section_ + ": " + message);
}

void StateReader::raw(void* out, std::size_t n, const char* what) {
  if (data_.size() - at_ < n) {
    std::ostringstream m;
    m << "truncated while reading " << what << " (needs " << n << " bytes, " << data_.size() - at_
      << " left)";
    fail(m.str());
  }
  if (n == 0) return;  // an empty vector's data() may be null
  std::memcpy(out, data_.data() + at_, n);
  at_ += n;
}

std::uint64_t StateReader::get_u64(const char* what) {
  std::uint64_t v;
  raw(&v, sizeof v, what);
  return v;
}

double StateReader::get_f64(const char* what) {
  double v;
  raw(&v, sizeof v, what);
  return v;
}

bool StateReader::get_bool(const char* what) {
  std::uint8_t b;
  raw(&b, 1, what);
  if (b > 1) fail(std::string(what) + " is " + std::to_string(b) + ", not a boolean (0 or 1)");
  return b == 1;
}

std::size_t StateReader::get_count(const char* what, std::size_t element_bytes) {
  const std::uint64_t n = get_u64(what);
  const std::size_t left = data_.size() - at_;
  if (element_bytes > 0 && n > left / element_bytes) {
    std::ostringstream m;
    m << "truncated or corrupted: " << what << " claims " << n << " elements of " << element_bytes
      << " bytes, " << left << " bytes left";
    fail(m.str());
  }
  return static_cast<std::size_t>(n);
}

std::string StateReader::get_string(const char* what) {
  std::string s(get_count(what, 1), '\0');
  raw(s.data(), s.size(), what);
  return s;
}

namespace {
void check_length(const StateReader& r, const char* what, std::size_t n,
                  std::optional<std::size_t> expected) {
  if (expected && n != *expected)
    r.fail(std::string(what) + " has " + std::to_string(n) + " entries, expected " +
           std::to_string(*expected));
}
}  // namespace

std::vector<double> StateReader::get_doubles(const char* what,
                                             std::optional<std::size_t> expected) {
  std::vector<double> v(get_count(what, sizeof(double)));
  check_length(*this, what, v.size(), expected);
  raw(v.data(), v.size() * sizeof(double), what);
  return v;
}

std::vector<Vec2> StateReader::get_vec2s(const char* what, std::optional<std::size_t> expected) {
  std::vector<Vec2> v(get_count(what, 2 * sizeof(double)));
  check_length(*this, what, v.size(), expected);
  for (Vec2& p : v) {
    p.x = get_f64(what);
    p.y = get_f64(what);
  }
  return v;
}
std::vector<int> StateReader::get_ints(const char* what, std::optional<std::size_t> expected) {
  std::vector<int> v(get_count(what, sizeof(int)));
  check_length(*this, what, v.size(), expected);
  raw(v.data(), v.size() * sizeof(int), what);
  return v;
}

void StateReader::expect_end() const {
  if (at_ != data_.size())
    fail(std::to_string(data_.size() - at_) +
         " bytes left unread: the file was written by another layout of this section");
}

// ---------------------------------------------------------------- file

// Reads at most what the header announces (and, for a regular file, no more than it holds):
// a device such as /dev/zero or a file of noise is refused after its first bytes, never read
// whole into memory.
StateFile StateFile::read(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_file(path, "cannot open it: " + errno_text());
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  std::string bytes;
  // Appends up to n bytes; false at the end of the file.
  auto read_more = [&](std::size_t n) {
    const std::size_t want = bytes.size() + n;
    while (bytes.size() < want) {
      char chunk[1 << 16];
      const ssize_t got = ::read(fd, chunk, std::min(sizeof chunk, want - bytes.size()));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) fail_file(path, "cannot read it: " + errno_text());
      if (got == 0) return false;
      bytes.append(chunk, static_cast<std::size_t>(got));
    }
    return true;
  };
  read_more(kHeader);
  if (bytes.size() < kHeader || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return parse(std::move(bytes), path);  // refused there: not a state file, or truncated
  const auto size = load<std::uint64_t>(bytes, sizeof kMagic + sizeof(std::uint32_t));
  struct stat st {};
  const bool regular = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  const std::uint64_t holds = regular && static_cast<std::uint64_t>(st.st_size) >= kHeader + 8
                                  ? static_cast<std::uint64_t>(st.st_size) - kHeader - 8
                                  : 0;
  if ((regular && size != holds) || size > kMaxPayload)
    fail_file(path, "truncated or padded: the header announces " + std::to_string(size) +
                        " payload bytes, the file holds " +
                        (regular ? std::to_string(holds) : std::string("an unknown number")));
  if (!read_more(static_cast<std::size_t>(size) + sizeof(std::uint64_t)) || read_more(1))
    fail_file(path, "truncated or padded: the header announces " + std::to_string(size) +
                        " payload bytes, the file holds " +
                        std::to_string(bytes.size() - std::min(bytes.size(), kHeader + 8)));
  return parse(std::move(bytes), path);
}

StateFile StateFile::parse(std::string bytes, const std::string& path) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    fail_file(path,
              "not a mushy DEM state file (it does not start with the magic string \"MUSHYDEM\")");
  if (bytes.size() < kHeader + sizeof(std::uint64_t))
    fail_file(path, "truncated: " + std::to_string(bytes.size()) +
                        " bytes, shorter than the header and checksum");
  const auto version = load<std::uint32_t>(bytes, sizeof kMagic);
  if (version != kStateFileVersion)
    fail_file(path, "format version " + std::to_string(version) + ", this build reads version " +
                        std::to_string(kStateFileVersion));
  const auto size = load<std::uint64_t>(bytes, sizeof kMagic + sizeof version);
  const std::size_t have = bytes.size() - kHeader - sizeof(std::uint64_t);
  if (size != have)
    fail_file(path, "truncated or padded: the header announces " + std::to_string(size) +
                        " payload bytes, the file holds " + std::to_string(have));
  const std::string_view payload(bytes.data() + kHeader, have);
  if (fnv1a(payload) != load<std::uint64_t>(bytes, kHeader + have))
    fail_file(path, "corrupted: the checksum does not match the content");

  StateFile f;
  f.path_ = path;
  StateReader r(path, "index", nullptr, payload);
  while (r.at_ < payload.size()) {
    std::string name = r.get_string("a section name");
    const std::size_t n = r.get_count("the section size", 1);
    f.sections_[name] = {kHeader + r.at_, n};
    r.at_ += n;
  }
  f.bytes_ = std::make_shared<const std::string>(std::move(bytes));
  return f;
}

StateReader StateFile::section(const std::string& name) const {
  const auto it = sections_.find(name);
  if (it == sections_.end()) {
    std::string have;
    for (const auto& [s, unused] : sections_) have += (have.empty() ? "" : ", ") + printable(s);
    fail_file(path_,
              "has no section '" + name + "' (it has: " + (have.empty() ? "none" : have) + ")");
  }
  return StateReader(path_, name, bytes_,
                     std::string_view(*bytes_).substr(it->second.first, it->second.second));
}

void StateWriter::put_parameters(const StateParameters& p) {
  put_u64(p.size());
  for (const auto& [key, value] : p) {
    put_string(key);
    put_string(value);
  }
}

void StateReader::expect_parameters(const StateParameters& expected) {
  const std::size_t n = get_count("the parameter count", 16);
  if (n != expected.size())
    fail("it lists " + std::to_string(n) + " parameters, this build " +
         std::to_string(expected.size()));
  for (const auto& [key, value] : expected) {
    const std::string k = get_string("a parameter name"), v = get_string("a parameter value");
    if (k != key) fail("parameter '" + printable(k) + "' where this build expects '" + key + "'");
    if (v != value)
      fail("written with " + key + " = " + printable(v) + ", but this engine has " + key + " = " +
           value + ": resume with the case that wrote the file");
  }
}

}  // namespace mushy::dem
