#include "support/schema/key_builders.h"

#include <linux/magic.h>
#include <sys/vfs.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "proto/enum_names.h"

namespace mushy::schema {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

double parse_bound(std::string_view t) {
  t = trim(t);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    throw std::logic_error("case schema: bad range bound '" + std::string(t) + "'");
  }
  return v;
}

// Ranges are declared as they are read: "(0, 95]", "[1, 100000]", "> 0", ">= 0", "" (any),
// with bounds in the key's display unit; `factor` converts them to SI.
Range interval(std::string_view text, double factor) {
  Range r;
  text = trim(text);
  if (text.empty()) return r;
  if (text.starts_with(">=")) {
    r.lo = parse_bound(text.substr(2)) * factor;
  } else if (text.starts_with(">")) {
    r.lo = parse_bound(text.substr(1)) * factor;
    r.lo_open = true;
  } else if (text.starts_with("<=")) {
    r.hi = parse_bound(text.substr(2)) * factor;
  } else if (text.starts_with("<")) {
    r.hi = parse_bound(text.substr(1)) * factor;
    r.hi_open = true;
  } else {
    const auto comma = text.find(',');
    if (comma == std::string_view::npos || text.size() < 5 ||
        (text.front() != '(' && text.front() != '[') ||
        (text.back() != ')' && text.back() != ']')) {
      throw std::logic_error("case schema: bad range '" + std::string(text) + "'");
    }
    r.lo_open = text.front() == '(';
    r.hi_open = text.back() == ')';
    r.lo = parse_bound(text.substr(1, comma - 1)) * factor;
    r.hi = parse_bound(text.substr(comma + 1, text.size() - comma - 2)) * factor;
  }
  return r;
}

// Called qualified: <filesystem> brings std::quoted, which argument lookup would prefer.
std::string quoted(std::string_view s) {
  std::string q = "\"";  // built by appending: GCC 12 warns falsely (-Wrestrict) on "x" + str
  q += s;
  q += '"';
  return q;
}

// What a forming case can have, per quantity, in SI: the smallest magnitude a positive value may
// take and the largest any value may take. Beyond them a value is a typo or a unit slip, and
// would overflow or underflow the engines' arithmetic later (issue 17), where the key is unknown.
struct PhysicalBounds {
  Dimension dim;
  double min_positive;
  double max;
};
constexpr PhysicalBounds kPhysical[] = {
    {dims::kLength, 1e-9, 100.0},     // 1 nm .. 100 m
    {dims::kTime, 1e-15, 1e7},        // 1 fs .. 4 months
    {dims::kSpeed, 1e-9, 1e3},        // 1 nm/s .. 1 km/s
    {dims::kFrequency, 1e-12, 1e12},  // strain rates
    {dims::kStiffness, 1e-6, 1e16},   // 65 MN/mm is 6.5e10 N/m
    {dims::kPressure, 1e-6, 1e18},    // 1 µPa .. moduli used as volume penalties (1e16 Pa)
    {dims::kDensity, 1e-2, 1e6},      // kg/m^3: lighter than air .. 100 × steel
    {dims::kViscosity, 1e-9, 1e16},   // Pa s: gases .. the capsule's 1e4 MPa s × 1e6
};

// Narrows a declared range to the quantity's physical bounds: an open "> 0" becomes
// ">= min_positive", a missing upper end the largest magnitude, a missing lower end its negative.
void narrow_to_physical(Range& r, Dimension dim, std::string& help, double factor,
                        const std::string& unit) {
  for (const PhysicalBounds& b : kPhysical) {
    if (b.dim != dim) continue;
    bool narrowed = false;
    if (!r.lo) {
      r.lo = -b.max;
      narrowed = true;
    } else if (*r.lo == 0.0 && r.lo_open) {
      r.lo = b.min_positive;
      r.lo_open = false;
      narrowed = true;
    }
    if (!r.hi) {
      r.hi = b.max;
      narrowed = true;
    }
    if (narrowed)
      help += " Bounded to what a forming case can have: " + r.describe(factor, unit) + ".";
    return;
  }
}

KeySpec base(std::string section, std::string name, KeyKind kind, std::string help) {
  KeySpec k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = kind;
  k.help = std::move(help);
  return k;
}

}  // namespace

KeySpec quantity(std::string section, std::string name, Dimension dim, std::string unit,
                 std::string dflt, std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kQuantity, std::move(help));
  k.dim = dim;
  k.unit_factor = parse_unit(unit).factor;
  k.unit = std::move(unit);
  k.default_text = schema::quoted(dflt);
  k.example = k.default_text;
  k.range = interval(range, k.unit_factor);
  narrow_to_physical(k.range, dim, k.help, k.unit_factor, k.unit);
  return k;
}

KeySpec optional_quantity(std::string section, std::string name, Dimension dim, std::string unit,
                          std::string example, std::string_view range, std::string help) {
  KeySpec k = quantity(std::move(section), std::move(name), dim, std::move(unit),
                       std::move(example), range, std::move(help));
  k.default_kind = DefaultKind::kUnset;
  k.default_text.clear();
  return k;
}

KeySpec percent(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help) {
  KeySpec k = quantity(std::move(section), std::move(name), dims::kPercent, "%", std::move(dflt),
                       range, std::move(help));
  k.kind = KeyKind::kPercent;
  return k;
}

KeySpec number(std::string section, std::string name, std::string dflt, std::string_view range,
               std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kNumber, std::move(help));
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.range = interval(range, 1.0);
  return k;
}

KeySpec optional_number(std::string section, std::string name, std::string example,
                        std::string_view range, std::string help) {
  KeySpec k =
      number(std::move(section), std::move(name), std::move(example), range, std::move(help));
  k.default_kind = DefaultKind::kUnset;
  k.default_text.clear();
  return k;
}

KeySpec integer(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help, std::string unit_note) {
  KeySpec k = number(std::move(section), std::move(name), std::move(dflt), range, std::move(help));
  k.kind = KeyKind::kInteger;
  k.unit_note = std::move(unit_note);
  return k;
}

KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kEnum, std::move(help));
  k.default_text = schema::quoted(allowed.front());  // the first allowed value is the default
  k.example = k.default_text;
  k.allowed = std::move(allowed);
  return k;
}

KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string dflt, std::string help) {
  KeySpec k = enumeration(std::move(section), std::move(name), std::move(allowed), std::move(help));
  k.default_text = schema::quoted(dflt);
  k.example = k.default_text;
  return k;
}

KeySpec enumeration(std::string section, std::string name,
                    const google::protobuf::EnumDescriptor* values, std::string dflt,
                    std::string help) {
  std::vector<std::string> allowed = contract::key_values(*values);
  if (dflt.empty()) dflt = allowed.front();
  return enumeration(std::move(section), std::move(name), std::move(allowed), std::move(dflt),
                     std::move(help));
}

KeySpec enumeration(std::string section, std::string name,
                    const google::protobuf::EnumDescriptor* values, std::string help) {
  return enumeration(std::move(section), std::move(name), values, "", std::move(help));
}

KeySpec boolean(std::string section, std::string name, bool dflt, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kBool, std::move(help));
  k.default_text = dflt ? "true" : "false";
  k.example = k.default_text;
  return k;
}

KeySpec string(std::string section, std::string name, std::string dflt, std::string help,
               std::function<std::string(const std::string&)> check) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kString, std::move(help));
  k.default_text = schema::quoted(dflt);
  k.example = k.default_text;
  k.check = std::move(check);
  return k;
}

KeySpec optional_string(std::string section, std::string name, std::string example,
                        std::string help, std::function<std::string(const std::string&)> check) {
  KeySpec k = string(std::move(section), std::move(name), std::move(example), std::move(help),
                     std::move(check));
  k.default_kind = DefaultKind::kUnset;
  k.default_text.clear();
  return k;
}

KeySpec percent_list(std::string section, std::string name, std::string dflt,
                     std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kPercentList, std::move(help));
  k.dim = dims::kPercent;
  k.unit = "%";
  k.unit_factor = 0.01;
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.range = interval(range, k.unit_factor);
  return k;
}

KeySpec integer_list(std::string section, std::string name, std::string dflt, std::size_t length,
                     std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kIntegerList, std::move(help));
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.list_length = length;
  k.range = interval(range, 1.0);
  return k;
}

std::string check_not_empty(const std::string& s) {
  return s.empty() ? "must not be empty" : "";
}

// A run name becomes a folder name: keep it portable.
std::string check_run_name(const std::string& s) {
  if (s.empty()) return "must not be empty";
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) {
      // Not the byte itself when it is part of a multi-byte character (the message stays UTF-8).
      const std::string what = static_cast<unsigned char>(c) < 0x80
                                   ? "'" + std::string(1, c) + "'"
                                   : std::string("a non-ASCII character");
      return "contains " + what +
             "; use letters, digits, '-', '_' and '.' (it names the results folder)";
    }
  }
  if (s == "." || s == "..") return "must not be '.' or '..'";
  // All ASCII by now: the bytes are the characters.
  if (s.size() > kMaxFolderName)
    return "has " + std::to_string(s.size()) + " characters; at most " +
           std::to_string(kMaxFolderName) + " (it names the results folder)";
  return "";
}

// What can be known without making anything: each folder name short enough, and the nearest
// existing ancestor a writable folder on a file system where folders can be made.
std::string check_output_dir(const std::string& s) {
  namespace fs = std::filesystem;
  if (s.empty()) return "must not be empty";
  const fs::path p(s);
  for (const fs::path& part : p)
    if (part.native().size() > kMaxFolderName)
      return "has a folder name of " + std::to_string(part.native().size()) +
             " characters; at most " + std::to_string(kMaxFolderName) + " each";
  std::error_code ec;
  const fs::path full = fs::absolute(p, ec).lexically_normal();
  if (ec) return "cannot be resolved: " + ec.message();
  fs::path at = full;
  while (!fs::exists(at, ec) && at.has_relative_path()) at = at.parent_path();
  const std::string allowed = "; give a folder that exists or can be made, and is writable";
  if (!fs::is_directory(at, ec))
    return (at == full ? "exists and is not a folder" : "'" + at.string() + "' is not a folder") +
           allowed;
  struct statfs fs_info {};
  if (::statfs(at.c_str(), &fs_info) == 0 &&
      (fs_info.f_type == PROC_SUPER_MAGIC || fs_info.f_type == SYSFS_MAGIC))
    return "'" + at.string() + "' is on a kernel file system (/proc, /sys): no folder can be made" +
           allowed;
  if (::access(at.c_str(), W_OK | X_OK) != 0)
    return "'" + at.string() + "' is not writable (" + std::strerror(errno) + ")" + allowed;
  return "";
}

std::string check_endpoint(const std::string& s) {
  for (std::string_view scheme : {"tcp://", "ipc://", "inproc://"}) {
    if (s.starts_with(scheme) && s.size() > scheme.size()) return "";
  }
  return "must be a ZeroMQ endpoint such as 'tcp://127.0.0.1:5555' or 'ipc:///tmp/fem'";
}

}  // namespace mushy::schema
