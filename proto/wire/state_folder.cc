#include "proto/wire/state_folder.h"

#include "proto/wire/errors.h"

namespace mushy::wire {

namespace {

constexpr std::size_t kMaxNameLength = 255;

bool allowed_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
         c == '_' || c == '-';
}

// Empty when `name` is a valid relative name, else why not.
std::string why_invalid(std::string_view name) {
  if (name.empty()) return "it is empty";
  if (name.size() > kMaxNameLength) return "it is over 255 characters";
  if (name.front() == '/') return "it is an absolute path";
  std::size_t start = 0;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string_view part = name.substr(start, end - start);
    if (part.empty() || part == "." || part == "..") return "it has an empty, '.' or '..' part";
    for (const char c : part)
      if (!allowed_char(c)) return "it has a character other than letters, digits, . _ - /";
    start = end + 1;
  }
  return "";
}

// For messages: at most 80 characters, anything outside printable ASCII as '?'.
std::string shown(std::string_view name) {
  std::string s;
  for (const char c : name.substr(0, 80)) s += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (name.size() > 80) s += "...";
  return s;
}

}  // namespace

StateFolder::StateFolder(std::filesystem::path folder) : folder_(std::move(folder)) {}

std::filesystem::path StateFolder::resolve(std::string_view name, std::string_view field) const {
  if (folder_.empty())
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       std::string(field) + " '" + shown(name) +
                           "' refused: this service was started without --state-dir, so it "
                           "writes and reads no state files (states are kept in memory only)");
  if (const std::string why = why_invalid(name); !why.empty())
    throw ServiceError(v1::ERROR_CODE_BAD_REQUEST,
                       std::string(field) + " '" + shown(name) + "' refused: " + why +
                           "; a state file is named relative to the service's state folder: "
                           "letters, digits, . _ - and '/' between parts, no '..'");
  return folder_ / std::filesystem::path(std::string(name));
}

}  // namespace mushy::wire
