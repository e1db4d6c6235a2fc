// Exceptions of the wire layer. Everything the client side throws derives from WireError; its
// what() names the service, the request kind and the sequence number where they are known.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "mushy/v1/mushy.pb.h"

namespace mushy::wire {

class WireError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Malformed, oversize or unexpected messages (wrong payload, wrong protocol version).
class ProtocolError : public WireError {
 public:
  using WireError::WireError;
};

// The peer is gone: silence past the liveness bound, or its process exited.
class PeerLost : public WireError {
 public:
  using WireError::WireError;
};

// A child process could not be started or did not announce its endpoint.
class SpawnError : public WireError {
 public:
  using WireError::WireError;
};

// The service answered with an Error envelope.
class RemoteError : public WireError {
 public:
  RemoteError(v1::ErrorCode code, std::string remote_message, const std::string& what);
  v1::ErrorCode code() const { return code_; }
  // The service's own message, without the service / request prefix of what().
  const std::string& remote_message() const { return remote_message_; }

 private:
  v1::ErrorCode code_;
  std::string remote_message_;
};

// Thrown by a service handler to answer with an Error of the given code. Any other exception
// escaping a handler becomes ERROR_CODE_INTERNAL with its what().
class ServiceError : public std::runtime_error {
 public:
  ServiceError(v1::ErrorCode code, const std::string& message);
  v1::ErrorCode code() const { return code_; }

 private:
  v1::ErrorCode code_;
};

}  // namespace mushy::wire
