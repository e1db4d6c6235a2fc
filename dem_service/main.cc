// dem_service: the distinct element side of the mushy contract, as its own process.
#include <memory>

#include "dem_service/dem_service.h"
#include "proto/wire/service_main.h"

int main(int argc, char** argv) {
  using namespace mushy;
  return wire::run_service(
      argc, argv, "dem_service",
      {v1::ROLE_DEM,
       "grains-2d-3d",
       {"plane-strain", "ellipse", "disc", "oseen-drag", "save-restore", "state-file",
        "axisymmetric", "spheroid", "sphere", "stokes-drag", "liquid-cells-3d"},
       "dem_service",
       ""},
      [](const wire::ServiceArgs& args) -> wire::Server::Handler {
        auto service = std::make_shared<dem::DemService>(args.state_folder());
        return [service](const v1::Envelope& req, wire::Progress& progress) {
          return service->handle(req, progress);
        };
      });
}
