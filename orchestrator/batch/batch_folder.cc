#include "orchestrator/batch/batch_folder.h"

#include <cctype>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>

#include "support/case.h"

namespace mushy::batch {

std::string case_identity(const Case& c) {
  std::istringstream in(c.resolved_toml());
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind('#', 0) == 0) continue;
    out += line.substr(0, line.find("  # ")) + "\n";
  }
  return out;
}

std::string folder_name(const std::string& setting) {
  std::string out;
  for (char ch : setting) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-')
      out += ch;
    else if (ch == '%')
      out += "pct";
    else if (ch != ' ' && ch != '+')
      out += '_';
  }
  return out;
}

bool claim_folder(const std::filesystem::path& dir, const std::string& file,
                  const std::string& identity, const std::string& command, std::ostream& err) {
  std::filesystem::create_directories(dir);
  const auto path = dir / file;
  if (!std::filesystem::exists(path)) {
    std::ofstream(path) << identity;
    return true;
  }
  std::ifstream in(path);
  const std::string before((std::istreambuf_iterator<char>(in)), {});
  if (before == identity) return true;
  err << "mushy " << command << ": " << dir.string() << " holds a " << command
      << " of another case or other --set (" << file << "); it was made with\n"
      << before << "and this one is\n"
      << identity << "its runs would not be comparable: give another --out or remove it\n";
  return false;
}

}  // namespace mushy::batch
