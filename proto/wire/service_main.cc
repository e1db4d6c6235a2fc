#include "proto/wire/service_main.h"

#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <thread>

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
    ServerOptions options = args.server_options();
    options.on_shutdown_while_busy = [] {
      // The closed socket's acknowledgements leave on ZeroMQ's I/O thread; terminating the
      // context would wait for them but also for the running handler. Loopback needs well
      // under this pause; a lost acknowledgement only makes the client see the exit instead.
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      std::_Exit(0);
    };
    Server server(args.bind, identity, options);
    server.announce();
    server.serve(handler);
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace mushy::wire
