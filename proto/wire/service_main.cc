#include "proto/wire/service_main.h"

#include <exception>
#include <iostream>

namespace mushy::wire {

int run_service(int argc, char** argv, const std::string& program, const ServiceIdentity& identity,
                const HandlerFactory& make_handler) {
  ServiceArgs args;
  Server::Handler handler;
  try {
    args = parse_service_args(argc, argv);
    if (args.help) {
      std::cout << service_usage(program);
      return 0;
    }
    args.load_keys();
    handler = make_handler(args);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 2;
  }
  args.apply_parent_death_signal();
  if (args.insecure)
    std::cerr << program << ": --insecure: any client reaching " << args.bind
              << " can command this service\n";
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
