#include "orchestrator/checkpoint_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mushy::orchestrator {
namespace {

// A state file in the run's folder is written relative to it, so a run folder moved or copied
// still resumes; one elsewhere (not written by mushy) stays as it is.
std::string stored_path(const std::filesystem::path& file, const std::filesystem::path& folder) {
  if (file.empty()) return "-";
  const auto rel = std::filesystem::absolute(file).lexically_normal().lexically_relative(
      std::filesystem::absolute(folder).lexically_normal());
  if (!rel.empty() && *rel.begin() != ".." && !rel.has_root_path()) return rel.string();
  return file.string();
}

// The state file a stored path names. Relative: in the log's folder. Absolute (logs before
// issue 17): as written, unless the folder was moved or copied since, and the file of that
// name beside the log is then the run's own.
std::filesystem::path resolved_path(const std::filesystem::path& stored,
                                    const std::filesystem::path& folder) {
  const auto here = std::filesystem::absolute(folder);
  if (stored.is_relative()) return (here / stored).lexically_normal();
  if (stored.parent_path().lexically_normal() != here.lexically_normal() &&
      std::filesystem::exists(here / stored.filename()))
    return here / stored.filename();
  return stored;
}

std::string line_of(const CheckpointLog::Entry& e, const std::filesystem::path& folder) {
  std::string s = std::to_string(e.increment) + " " + stored_path(e.state_file, folder);
  char b[64];
  for (const auto* v : {&e.taken, &e.returned}) {
    s += " " + std::to_string(v->size());
    for (double x : *v) {
      std::snprintf(b, sizeof b, " %a", x);
      s += b;
    }
  }
  return s + " end\n";
}

std::optional<CheckpointLog::Entry> parse(const std::string& line,
                                          const std::filesystem::path& folder) {
  std::istringstream in(line);
  CheckpointLog::Entry e;
  std::string file;
  if (!(in >> e.increment >> file)) return std::nullopt;
  if (file != "-") e.state_file = resolved_path(file, folder);
  for (auto* v : {&e.taken, &e.returned}) {
    std::size_t n = 0;
    if (!(in >> n) || n > 1000000) return std::nullopt;
    for (std::size_t i = 0; i < n; ++i) {
      std::string t;
      if (!(in >> t)) return std::nullopt;
      char* end = nullptr;
      const double x = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0') return std::nullopt;
      v->push_back(x);
    }
  }
  std::string tail;
  if (!(in >> tail) || tail != "end") return std::nullopt;
  return e;
}

}  // namespace

void CheckpointLog::append(const Entry& e) const {
  const std::string s = line_of(e, file_.parent_path());
  const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot open the checkpoint log " + file_.string());
  const bool ok =
      ::write(fd, s.data(), s.size()) == static_cast<ssize_t>(s.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write the checkpoint log " + file_.string());
}

std::vector<CheckpointLog::Entry> CheckpointLog::entries() const {
  std::vector<Entry> out;
  std::ifstream in(file_);
  if (!in) return out;
  std::string line;
  while (std::getline(in, line)) {
    if (auto e = parse(line, file_.parent_path())) {
      if (!out.empty() && e->increment <= out.back().increment)
        throw std::runtime_error(file_.string() + ": increments out of order (" +
                                 std::to_string(e->increment) + " after " +
                                 std::to_string(out.back().increment) +
                                 "): not a checkpoint log of one run");
      out.push_back(std::move(*e));
    } else if (in.peek() != std::char_traits<char>::eof()) {
      throw std::runtime_error(file_.string() + ": line '" + line.substr(0, 60) +
                               "' is not a checkpoint line (only the last may be torn)");
    }
  }
  return out;
}

std::optional<CheckpointLog::Entry> CheckpointLog::last() const {
  auto all = entries();
  if (all.empty()) return std::nullopt;
  return all.back();
}

void CheckpointLog::truncate_after(std::uint32_t increment) const {
  std::string kept;
  for (const auto& e : entries())
    if (e.increment <= increment) kept += line_of(e, file_.parent_path());
  const auto tmp = file_.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kept;
    if (!out) throw std::runtime_error("cannot rewrite the checkpoint log " + file_.string());
  }
  std::filesystem::rename(tmp, file_);
}

}  // namespace mushy::orchestrator
