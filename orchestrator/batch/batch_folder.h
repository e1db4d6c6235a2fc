// What the study and the sweep share about their folders: when two settings are the same run,
// and whether a folder is this batch's or another one's.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>

namespace mushy {
class Case;
}

namespace mushy::batch {

// The case as its run takes it, without comments (source, overrides, where each value came
// from): two settings with the same identity are the same run.
std::string case_identity(const Case& c);

// A folder name (and run.name) out of a setting ("fem.die_angle=-1 deg" ->
// "fem.die_angle_-1deg", "20 %" -> "20pct", "1e+8" -> "1e8"): letters, digits, '.' and '-'
// kept, '%' spelled, spaces and '+' dropped, the rest '_'.
std::string folder_name(const std::string& setting);

// Creates dir and records `identity` in dir/<file>, or checks that the one recorded there is
// the same. False (with a message on err naming both) when dir holds another batch.
bool claim_folder(const std::filesystem::path& dir, const std::string& file,
                  const std::string& identity, const std::string& command, std::ostream& err);

}  // namespace mushy::batch
