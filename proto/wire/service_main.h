#pragma once
// The body of every service executable's main(): parse the common command line
// (service_args.h), load the keys, bind, announce the endpoint, serve until Shutdown. Returns
// the process's exit status: 0 after Shutdown, 2 for a bad command line, 1 if serving failed.
#include <functional>
#include <string>

#include "proto/wire/server.h"
#include "proto/wire/service_args.h"

namespace mushy::wire {

// Makes the service's handler once the command line is known (the state folder is in it).
using HandlerFactory = std::function<Server::Handler(const ServiceArgs& args)>;

int run_service(int argc, char** argv, const std::string& program, const ServiceIdentity& identity,
                const HandlerFactory& make_handler);

}  // namespace mushy::wire
