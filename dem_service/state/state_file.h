#pragma once
// The DEM's checkpoint file: the state a run continues from, bit for bit (resume after a kill,
// a run restarted from increment k).
//
//   "MUSHYDEM"  8 bytes of magic
//   u32         format version (kStateFileVersion)
//   u64         payload bytes
//   payload     named sections, each: string name, u64 bytes, the section's content
//   u64         FNV-1a checksum of the payload
//
// Numbers are raw little-endian bytes (doubles exactly as in memory); a string or a vector is
// its u64 length, then its elements. The writer of a section and its reader list the same
// fields in the same order; the reader checks every length against what is left and against
// the size the caller expects, and names the file, the section and the field when it fails.
// Every failure is a std::invalid_argument.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "support/vec2.h"

namespace mushy::dem {

inline constexpr std::uint32_t kStateFileVersion = 1;

// The (case key, exact value) list a state file was written with; a reader refuses any other.
using StateParameters = std::vector<std::pair<std::string, std::string>>;

class StateWriter {
 public:
  // Sections do not nest: begin one, write its fields, end it.
  void begin_section(const std::string& name);
  void end_section();

  void put_u64(std::uint64_t v);
  void put_f64(double v);
  void put_bool(bool v);
  void put_string(std::string_view s);
  void put_doubles(const std::vector<double>& v);
  void put_vec2s(const std::vector<Vec2>& v);
  void put_ints(const std::vector<int>& v);  // 32-bit each
  void put_parameters(const StateParameters& p);

  // The whole file, as bytes.
  std::string bytes() const;
  // Writes the file atomically: `<path>.tmp`, flushed to disk, then renamed over `path`, so an
  // interrupted write leaves the previous checkpoint (or none), never a torn one.
  void write_file(const std::string& path) const;

 private:
  void raw(const void* data, std::size_t n);
  std::string payload_;
  std::size_t open_ = std::string::npos;  // where the open section's size field is
};

// One section of a state file, read field by field.
class StateReader {
 public:
  std::uint64_t get_u64(const char* what);
  double get_f64(const char* what);
  bool get_bool(const char* what);
  std::string get_string(const char* what);
  // `expected`: the length the caller needs (else any that fits the section).
  std::vector<double> get_doubles(const char* what, std::optional<std::size_t> expected = {});
  std::vector<Vec2> get_vec2s(const char* what, std::optional<std::size_t> expected = {});
  std::vector<int> get_ints(const char* what, std::optional<std::size_t> expected = {});
  // A length field checked against the bytes left (each element at least `element_bytes`).
  std::size_t get_count(const char* what, std::size_t element_bytes);
  // Reads a put_parameters list and throws (fail) unless it is `expected`, naming the first key
  // whose value differs: "written with K = A, but this engine has K = B: resume with the case
  // that wrote the file".
  void expect_parameters(const StateParameters& expected);
  // Throws unless every byte of the section was read (a writer / reader mismatch).
  void expect_end() const;
  // std::invalid_argument "state file '<path>', section <name>: <message>".
  [[noreturn]] void fail(const std::string& message) const;

  const std::string& path() const { return path_; }

 private:
  friend class StateFile;
  StateReader(std::string path, std::string section, std::shared_ptr<const std::string> bytes,
              std::string_view data)
      : path_(std::move(path)),
        section_(std::move(section)),
        bytes_(std::move(bytes)),
        data_(data) {}
  void raw(void* out, std::size_t n, const char* what);
  std::string path_, section_;
  std::shared_ptr<const std::string> bytes_;  // keeps data_ alive past the StateFile
  std::string_view data_;
  std::size_t at_ = 0;
};

// A state file read into memory and checked (magic, version, sizes, checksum).
class StateFile {
 public:
  // Throws std::invalid_argument naming the path and the problem (missing, truncated, not a
  // state file, another format version, corrupted).
  static StateFile read(const std::string& path);
  // The same checks on bytes already in memory (`path` names them in messages).
  static StateFile parse(std::string bytes, const std::string& path);

  bool has(const std::string& section) const { return sections_.count(section) != 0; }
  // Throws when the file has no such section.
  StateReader section(const std::string& name) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::shared_ptr<const std::string> bytes_;
  std::map<std::string, std::pair<std::size_t, std::size_t>> sections_;  // offset, bytes
};

}  // namespace mushy::dem
