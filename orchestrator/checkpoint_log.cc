#include "orchestrator/checkpoint_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mushy::orchestrator {
namespace {

std::string line_of(const CheckpointLog::Entry& e) {
  std::string s = std::to_string(e.increment) + " " +
                  (e.state_file.empty() ? std::string("-") : e.state_file.string());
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

std::optional<CheckpointLog::Entry> parse(const std::string& line) {
  std::istringstream in(line);
  CheckpointLog::Entry e;
  std::string file;
  if (!(in >> e.increment >> file)) return std::nullopt;
  if (file != "-") e.state_file = file;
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
  const std::string s = line_of(e);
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
    if (auto e = parse(line)) {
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
    if (e.increment <= increment) kept += line_of(e);
  const auto tmp = file_.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kept;
    if (!out) throw std::runtime_error("cannot rewrite the checkpoint log " + file_.string());
  }
  std::filesystem::rename(tmp, file_);
}

}  // namespace mushy::orchestrator
