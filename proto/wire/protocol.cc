#include "proto/wire/protocol.h"

#include <cstdio>
#include <limits>

#include "proto/wire/errors.h"

namespace mushy::wire {

namespace {

std::string strip_prefix(const std::string& name, std::string_view prefix) {
  if (name.compare(0, prefix.size(), prefix) == 0) return name.substr(prefix.size());
  return name;
}

}  // namespace

namespace {
// "1000 bytes", "64.0 KiB (65562 bytes)"
std::string describe_size(std::size_t bytes) {
  if (bytes < 1024) return format_bytes(bytes);
  return format_bytes(bytes) + " (" + std::to_string(bytes) + " bytes)";
}
}  // namespace

std::string payload_name(v1::Envelope::PayloadCase payload_case) {
  if (payload_case == v1::Envelope::PAYLOAD_NOT_SET) return "(no payload)";
  // The oneof case value is the field number of the payload.
  const auto* field = v1::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(payload_case));
  if (field == nullptr) return "(unknown payload " + std::to_string(payload_case) + ")";
  return field->name();
}

std::string payload_name(const v1::Envelope& envelope) {
  return payload_name(envelope.payload_case());
}

std::string role_name(v1::Role role) {
  return strip_prefix(v1::Role_Name(role), "ROLE_");
}

std::string error_code_name(v1::ErrorCode code) {
  return strip_prefix(v1::ErrorCode_Name(code), "ERROR_CODE_");
}

std::string format_bytes(std::size_t bytes) {
  char buffer[64];
  if (bytes < 1024) {
    std::snprintf(buffer, sizeof buffer, "%zu bytes", bytes);
  } else if (bytes < (std::size_t{1} << 20)) {
    std::snprintf(buffer, sizeof buffer, "%.1f KiB", static_cast<double>(bytes) / 1024.0);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.1f MiB",
                  static_cast<double>(bytes) / static_cast<double>(std::size_t{1} << 20));
  }
  return buffer;
}

std::string encode(const v1::Envelope& envelope, std::size_t max_bytes) {
  const std::size_t size = envelope.ByteSizeLong();
  if (size > max_bytes) {
    throw ProtocolError("envelope '" + payload_name(envelope) + "' is " + describe_size(size) +
                        ", above the message limit of " + describe_size(max_bytes));
  }
  std::string bytes;
  if (!envelope.SerializeToString(&bytes)) {
    throw ProtocolError("cannot serialise envelope '" + payload_name(envelope) + "'");
  }
  return bytes;
}

v1::Envelope decode(std::string_view bytes, std::size_t max_bytes) {
  if (bytes.size() > max_bytes) {
    throw ProtocolError("message of " + describe_size(bytes.size()) +
                        " is above the message limit of " + describe_size(max_bytes));
  }
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw ProtocolError("message of " + describe_size(bytes.size()) +
                        " is above what Protobuf can parse (2 GiB)");
  }
  v1::Envelope envelope;
  if (!envelope.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    throw ProtocolError("message of " + std::to_string(bytes.size()) +
                        " bytes is not a mushy.v1.Envelope");
  }
  return envelope;
}

std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    // The length of the sequence c starts, and the range its second byte must lie in
    // (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c < 0x80)
      n = 1;
    else if (c >= 0xC2 && c <= 0xDF)
      n = 2;
    else if (c == 0xE0)
      n = 3, lo = 0xA0;
    else if (c >= 0xE1 && c <= 0xEC)
      n = 3;
    else if (c == 0xED)
      n = 3, hi = 0x9F;
    else if (c >= 0xEE && c <= 0xEF)
      n = 3;
    else if (c == 0xF0)
      n = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      n = 4;
    else if (c == 0xF4)
      n = 4, hi = 0x8F;
    bool ok = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      ok = k == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (ok) {
      out.append(s.substr(i, n));
      i += n;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

v1::Envelope make_error(v1::ErrorCode code, std::string message) {
  v1::Envelope envelope;
  auto* error = envelope.mutable_error();
  error->set_code(code);
  // A message may quote bytes from a file or a request: a string field must stay UTF-8, or
  // the reply cannot be parsed at all (issue 17: 9 such replies).
  error->set_message(valid_utf8(message));
  return envelope;
}

}  // namespace mushy::wire
