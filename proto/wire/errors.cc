#include "proto/wire/errors.h"

namespace mushy::wire {

RemoteError::RemoteError(v1::ErrorCode code, std::string remote_message, const std::string& what)
    : WireError(what), code_(code), remote_message_(std::move(remote_message)) {}

ServiceError::ServiceError(v1::ErrorCode code, const std::string& message)
    : std::runtime_error(message), code_(code) {}

}  // namespace mushy::wire
