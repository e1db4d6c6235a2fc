// Test service: FEM role, backend "echo". FemAdvance{k} answers InterfaceState{increment k};
// k = 666 aborts the process (to test crash detection).
#include <sys/resource.h>

#include <cstdlib>
#include <exception>
#include <iostream>

#include "proto/wire/errors.h"
#include "proto/wire/server.h"
#include "proto/wire/service_args.h"

int main(int argc, char** argv) {
  using namespace mushy;
  wire::ServiceArgs args;
  try {
    args = wire::parse_service_args(argc, argv);
    args.load_keys();
  } catch (const std::exception& e) {
    std::cerr << "wire_echo_service: " << e.what() << "\n";
    return 2;
  }
  if (args.help) {
    std::cout << wire::service_usage(argv[0]);
    return 0;
  }
  wire::Server server(args.bind, {v1::ROLE_FEM, "echo", {"plane-strain"}, "echo_service", ""},
                      args.server_options());
  server.announce();
  server.serve([](const v1::Envelope& request, wire::Progress& progress) {
    if (!request.has_fem_advance()) {
      throw wire::ServiceError(
          v1::ERROR_CODE_BAD_REQUEST,
          "echo_service only serves fem_advance, got '" + wire::payload_name(request) + "'");
    }
    progress.set("echoing", 1.0);
    if (request.fem_advance().increment() == 666) {
      rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
      std::abort();
    }
    v1::Envelope reply;
    reply.mutable_interface_state()->set_increment(request.fem_advance().increment());
    return reply;
  });
  std::cerr << "echo_service: shut down\n";
  return 0;
}
