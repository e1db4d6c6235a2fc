// fem_dealii: the deal.II capsule FEM as an FEM service process.
#include "fem_service/backends/dealii/dealii_backend.h"
#include "fem_service/fem_service.h"

int main(int argc, char** argv) {
  return mushy::fem::run_fem_service(argc, argv, std::make_unique<mushy::fem::DealiiBackend>());
}
