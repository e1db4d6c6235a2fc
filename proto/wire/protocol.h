// Envelope-level helpers of the mushy.v1 contract: the protocol version, payload names for
// messages, and size-capped encoding. The legal call order is in proto/mushy/v1/mushy.proto.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "mushy/v1/mushy.pb.h"

namespace mushy::wire {

// Bumped on any breaking change of mushy.v1 (see the evolution rules in mushy.proto).
// 2: the enumerated setup fields (friction law, contact laws, free surface, packing method, the
// liquid's flow) are proto enums, no longer strings; the axisymmetric interface is the meridian
// profile (InterfaceState.meridian). 3: a state file is a name in the service's state folder
// (SaveState.file, RestoreState.file, DemSetup.state_file), no longer a path.
inline constexpr uint32_t kProtocolVersion = 3;

// Default cap on one encoded envelope (a DEM frame of ~10^6 grains fits well below it).
inline constexpr std::size_t kDefaultMaxMessageBytes = std::size_t{256} << 20;

// Name of the payload field of the envelope, e.g. "fem_advance"; "(no payload)" when unset.
std::string payload_name(const v1::Envelope& envelope);
std::string payload_name(v1::Envelope::PayloadCase payload_case);

// "FEM", "DEM", "ORCHESTRATOR", "UNSPECIFIED" (the enum name without its prefix).
std::string role_name(v1::Role role);
// "INVALID_SETUP", ... (the enum name without its prefix).
std::string error_code_name(v1::ErrorCode code);

// Serialises an envelope; throws ProtocolError when it is larger than max_bytes.
std::string encode(const v1::Envelope& envelope, std::size_t max_bytes = kDefaultMaxMessageBytes);

// Parses an envelope; throws ProtocolError when bytes exceed max_bytes or are not an Envelope.
v1::Envelope decode(std::string_view bytes, std::size_t max_bytes = kDefaultMaxMessageBytes);

// An Error envelope (no protocol_version / sequence / sender; the caller fills them).
// An Error envelope; the message is made valid UTF-8 (valid_utf8) on the way.
v1::Envelope make_error(v1::ErrorCode code, std::string message);

// `s` with every byte that does not belong to a well-formed UTF-8 sequence replaced by '?'.
std::string valid_utf8(std::string_view s);

// "12.5 MiB", for messages about sizes.
std::string format_bytes(std::size_t bytes);

}  // namespace mushy::wire
