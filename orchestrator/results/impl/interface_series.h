// The capsule's interface history of a results file (/interface: coords per increment, the
// segments fixed for the run). Private to mushy_results; layout in docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {

// Checks the interface's coordinates are x, y pairs and returns the node count; the message of
// std::invalid_argument starts with `where`.
size_t interface_nodes(const mushy::v1::InterfaceState& iface, const std::string& where);

class InterfaceSeries {
 public:
  InterfaceSeries() = default;  // no interface (mode "none"): nothing stored

  // The setup's interface of `nodes` nodes (interface_nodes): checks its segments (index pairs
  // below the node count; throws std::invalid_argument) and creates /interface when nodes > 0.
  static InterfaceSeries create(hid_t file, const mushy::v1::InterfaceState& iface, size_t nodes);
  // The /interface of an existing file (none stored: an empty series).
  static InterfaceSeries open(hid_t file);

  // Throws std::invalid_argument unless the interface of increment k keeps the setup's node
  // count, segments (or sends no segments) and kind (InterfaceState.meridian: a file of protocol
  // version 1, a whole section in axisymmetry, is not continued with meridian profiles).
  void check(const mushy::v1::InterfaceState& iface, int64_t k) const;

  // A row of /interface/coords (none without an interface).
  void append(const mushy::v1::InterfaceState& iface);

  // 0 without a capsule.
  size_t nodes() const { return nodes_; }

 private:
  std::optional<AppendableDataset> coords_;
  size_t nodes_ = 0;
  std::vector<uint32_t> segments_;
  bool meridian_ = false;  // /interface@meridian (absent: false)
};

}  // namespace mushy::results::internal
