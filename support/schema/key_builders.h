#pragma once
// The builders a module declares its case keys with: one call per key gives its section, name,
// kind, default, allowed range or values and help text (support/case_schema.h's KeySpec).
// Ranges are written as they are read, "(0, 95]", "[1, 100000]", "> 0", ">= 0" or "" (any),
// in the key's display unit; defaults and examples are TOML text, e.g. "65 MN/mm" or "[4, 4]".
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "support/case_schema.h"

namespace google::protobuf {
class EnumDescriptor;
}

namespace mushy::schema {

using StringCheck = std::function<std::string(const std::string&)>;

// A quantity "number unit" of dimension `dim`, shown in `unit`.
KeySpec quantity(std::string section, std::string name, Dimension dim, std::string unit,
                 std::string dflt, std::string_view range, std::string help);
// A quantity left unset when the case does not set it; `example` is for messages.
KeySpec optional_quantity(std::string section, std::string name, Dimension dim, std::string unit,
                          std::string example, std::string_view range, std::string help);
// "80 %", stored as a fraction.
KeySpec percent(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help);
KeySpec number(std::string section, std::string name, std::string dflt, std::string_view range,
               std::string help);
// A number left unset when the case does not set it; `example` is for messages.
KeySpec optional_number(std::string section, std::string name, std::string example,
                        std::string_view range, std::string help);
// `unit_note`: a non-quantity unit shown with the kind, e.g. "MiB".
KeySpec integer(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help, std::string unit_note = "");
// The first allowed value is the default.
KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string help);
KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string dflt, std::string help);
// An enumeration of a contract enum's values (proto/enum_names.h: LIQUID_MODEL_CELLS_VOLUME is
// "cells-volume"), so the list exists once, in mushy.proto. `dflt` empty: the first value.
KeySpec enumeration(std::string section, std::string name,
                    const google::protobuf::EnumDescriptor* values, std::string dflt,
                    std::string help);
KeySpec enumeration(std::string section, std::string name,
                    const google::protobuf::EnumDescriptor* values, std::string help);
KeySpec boolean(std::string section, std::string name, bool dflt, std::string help);
KeySpec string(std::string section, std::string name, std::string dflt, std::string help,
               StringCheck check);
KeySpec optional_string(std::string section, std::string name, std::string example,
                        std::string help, StringCheck check);
KeySpec percent_list(std::string section, std::string name, std::string dflt,
                     std::string_view range, std::string help);
// `length`: required number of elements, 0 = any.
KeySpec integer_list(std::string section, std::string name, std::string dflt, std::size_t length,
                     std::string_view range, std::string help);

// String checks: "" when the value is fine, else what is wrong and what is allowed.
std::string check_not_empty(const std::string& s);
// The longest folder name most file systems take (NAME_MAX).
inline constexpr std::size_t kMaxFolderName = 255;
std::string check_run_name(const std::string& s);
// run.output_dir: refuses what cannot hold the run's folder (checked without making anything).
std::string check_output_dir(const std::string& s);
std::string check_endpoint(const std::string& s);

}  // namespace mushy::schema
