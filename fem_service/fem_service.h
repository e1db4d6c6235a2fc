#pragma once
// The FEM side of the contract around any FemBackend: request checks, increment order,
// save/restore by tag, and the error codes of mushy.v1.
#include <map>
#include <memory>
#include <string>

#include "fem_service/fem_backend.h"
#include "proto/wire/checkpoints.h"

namespace mushy::fem {

class FemService {
 public:
  explicit FemService(std::unique_ptr<FemBackend> backend) : backend_(std::move(backend)) {}
  v1::Envelope handle(const v1::Envelope& request, wire::Progress& progress);
  const FemBackend& backend() const { return *backend_; }

 private:
  // The magnet's own height reduction next to the workpiece's (InterfaceState.magnet_reduction).
  void set_magnet_reduction(v1::InterfaceState& s) const;

  std::unique_ptr<FemBackend> backend_;
  double magnet_height_ = 0.0;  // geometry.magnet_height, h0
  bool set_up_ = false;
  std::uint32_t increment_ = 0;
  wire::Checkpoints<std::shared_ptr<const FemBackend::State>> saved_;
};

// The body of every fem_<backend> executable's main().
int run_fem_service(int argc, char** argv, std::unique_ptr<FemBackend> backend);

}  // namespace mushy::fem
