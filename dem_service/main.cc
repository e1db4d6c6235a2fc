// dem_service: the distinct element side of the mushy contract, as its own process.
#include <iostream>

#include "dem_service/dem_service.h"
#include "proto/wire/server.h"
#include "proto/wire/service_args.h"

int main(int argc, char** argv) {
  using namespace mushy;
  wire::ServiceArgs args;
  try {
    args = wire::parse_service_args(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "dem_service: " << e.what() << "\n";
    return 2;
  }
  if (args.help) {
    std::cout << wire::service_usage("dem_service");
    return 0;
  }
  args.apply_parent_death_signal();
  try {
    wire::Server server(args.bind,
                        {v1::ROLE_DEM,
                         "ellipse-2d",
                         {"plane-strain", "ellipse", "disc", "oseen-drag", "save-restore"},
                         "dem_service",
                         ""},
                        args.server_options());
    server.announce();
    dem::DemService service;
    server.serve([&](const v1::Envelope& req, wire::Progress& progress) {
      return service.handle(req, progress);
    });
  } catch (const std::exception& e) {
    std::cerr << "dem_service: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
