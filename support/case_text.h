#pragma once
// Text helpers of the case reader (case.cc, case_builder.cc): lists, trimming, and TOML values
// written so that they read back the same.
#include <string>
#include <string_view>
#include <vector>

namespace mushy::case_text {

std::string join(const std::vector<std::string>& parts, std::string_view sep);
std::string_view trim(std::string_view s);  // spaces and tabs at both ends
// A TOML basic string.
std::string toml_quote(std::string_view s);
// A double as a TOML float that reads back exactly.
std::string toml_float(double v);
// For comments: one line.
std::string one_line(std::string s);

}  // namespace mushy::case_text
