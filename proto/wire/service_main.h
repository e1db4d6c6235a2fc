#pragma once
// The body of every service executable's main(): parse the common command line
// (service_args.h), bind, announce the endpoint, serve until Shutdown. Returns the process's
// exit status: 0 after Shutdown, 2 for a bad command line, 1 if serving failed.
#include <string>

#include "proto/wire/server.h"

namespace mushy::wire {

int run_service(int argc, char** argv, const std::string& program, const ServiceIdentity& identity,
                const Server::Handler& handler);

}  // namespace mushy::wire
