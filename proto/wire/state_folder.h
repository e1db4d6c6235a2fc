// Where a service may read and write state files: one folder given on its command line
// (--state-dir, the run's folder for a child of the orchestrator). The contract carries a
// file's name relative to it, never a path: a client cannot make a service touch a file
// elsewhere.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mushy::wire {

class StateFolder {
 public:
  StateFolder() = default;  // none: state files refused, states kept in memory only
  explicit StateFolder(std::filesystem::path folder);

  bool empty() const { return folder_.empty(); }
  const std::filesystem::path& folder() const { return folder_; }

  // The file `name` names inside the folder. A name is 1 to 255 characters of letters, digits,
  // '.', '_', '-' and '/' between parts; no part empty, "." or "..", no leading '/'. Throws
  // ServiceError BAD_REQUEST naming `field` and what is allowed (or that no folder was given).
  std::filesystem::path resolve(std::string_view name, std::string_view field) const;

 private:
  std::filesystem::path folder_;
};

}  // namespace mushy::wire
