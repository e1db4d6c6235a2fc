// The keys that let a service obey only its own run: ZeroMQ CURVE (CurveZMQ, RFC 26) with one
// server key pair and one client key pair made per run. The service holds its secret key and
// the one client public key it accepts; the client holds the service's public key and its own
// pair. Keys are Z85 text, 40 characters (32 bytes).
//
// Key files are text, one "name value" line each, and comment lines starting with '#':
//   service side:  server-secret Z85   client-public Z85
//   client side:   server-public Z85   client-public Z85   client-secret Z85
// They must not be readable by group or others (a secret in them); read_* refuses such a file.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace mushy::wire {

// What a service needs: its secret key and the client public key it accepts.
struct ServiceKeys {
  std::string server_secret;
  std::string client_public;
  // The server's public key, derived from its secret.
  std::string server_public() const;
  std::string text() const;  // the key-file form
};

// What a client needs: the service's public key and the client's own pair.
struct ClientKeys {
  std::string server_public;
  std::string client_public;
  std::string client_secret;
  std::string text() const;
};

// One run's keys for one service: both halves, made together.
struct RunKeys {
  ServiceKeys service;
  ClientKeys client;
  // New random pairs (libsodium through libzmq). Throws WireError if this libzmq has no CURVE.
  static RunKeys generate();
};

// Parse the key-file text; `source` names it in messages. Throw std::invalid_argument naming
// the line, the key and what is allowed.
ServiceKeys parse_service_keys(std::string_view text, std::string_view source);
ClientKeys parse_client_keys(std::string_view text, std::string_view source);

// Read a key file; refuses a missing file, one readable by group or others, or one over 4 KiB.
ServiceKeys read_service_keys(const std::filesystem::path& file);
ClientKeys read_client_keys(const std::filesystem::path& file);

// Writes text to a new file of mode 0600 (refuses to overwrite an existing one).
void write_key_file(const std::filesystem::path& file, const std::string& text);

// The 32 key bytes of a Z85 key; throws std::invalid_argument for anything but 40 Z85 chars.
std::string decode_key(std::string_view z85, std::string_view what);

}  // namespace mushy::wire
