#pragma once
// The orchestrator's side of a run's checkpoints (results/<run>/checkpoint.log): one line per
// increment whose DEM state file was written, with the pressures of two-way coupling, so that
// `mushy resume` knows the last increment it can continue from and what the FEM takes next.
//
//   <increment> <state file> <n> <x_1 .. x_n> <m> <y_1 .. y_m> end
//
// The state file is relative to the log's folder (the run's), so a moved or copied run folder
// resumes; logs written before that hold absolute paths and are still read. Entries returned
// hold absolute paths (the DEM runs in another working directory).
//
// x: the pressure the FEM took, y: what the DEM returned (Pa, hexadecimal floating point so the
// values come back exactly; n = m = 0 outside two-way runs). A line is complete only with its
// final "end": a line torn by a kill is ignored. The DEM alternates between two state files so
// the one a complete line names is never the one being written.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mushy::orchestrator {

class CheckpointLog {
 public:
  struct Entry {
    std::uint32_t increment = 0;
    std::filesystem::path state_file;  // absolute once read; empty: no DEM in the run
    std::vector<double> taken, returned;
  };

  explicit CheckpointLog(std::filesystem::path file) : file_(std::move(file)) {}
  // Appends a line and flushes it to disk (fsync) before returning.
  void append(const Entry& e) const;
  // The last complete line, if any. Throws std::runtime_error for a file that is not a
  // checkpoint log.
  std::optional<Entry> last() const;
  // Drops every line after `increment` (a resumed run rewrites them).
  void truncate_after(std::uint32_t increment) const;
  const std::filesystem::path& file() const { return file_; }

 private:
  std::vector<Entry> entries() const;
  std::filesystem::path file_;
};

}  // namespace mushy::orchestrator
