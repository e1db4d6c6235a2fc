#include "proto/wire/service_main.h"

#include <exception>
#include <iostream>

#include "proto/wire/service_args.h"

namespace mushy::wire {

int run_service(int argc, char** argv, const std::string& program, const ServiceIdentity& identity,
                const Server::Handler& handler) {
  ServiceArgs args;
  try {
    args = parse_service_args(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  if (args.help) {
    std::cout << service_usage(program);
    return 0;
  }
  args.apply_parent_death_signal();
  try {
    Server server(args.bind, identity, args.server_options());
    server.announce();
    server.serve(handler);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace mushy::wire
