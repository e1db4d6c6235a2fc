#include "orchestrator/results/impl/interface_series.h"

#include <algorithm>
#include <stdexcept>

namespace mushy::results::internal {

size_t interface_nodes(const mushy::v1::InterfaceState& iface, const std::string& where) {
  if (iface.dimension_nodes() != 0 && iface.dimension_nodes() != 2) {
    throw std::invalid_argument(where + ": InterfaceState.dimension_nodes is " +
                                std::to_string(iface.dimension_nodes()) +
                                "; only 2 coordinates per node are stored");
  }
  if (iface.coords_size() % 2 != 0) {
    throw std::invalid_argument(where + ": InterfaceState.coords has " +
                                std::to_string(iface.coords_size()) +
                                " values; expected x, y pairs");
  }
  return static_cast<size_t>(iface.coords_size()) / 2;
}

InterfaceSeries InterfaceSeries::create(hid_t file, const mushy::v1::InterfaceState& iface,
                                        size_t nodes) {
  InterfaceSeries s;
  s.nodes_ = nodes;
  s.segments_.assign(iface.segments().begin(), iface.segments().end());
  s.meridian_ = iface.meridian();
  if (s.segments_.size() % 2 != 0) {
    throw std::invalid_argument("write_setup: InterfaceState.segments has an odd count (" +
                                std::to_string(s.segments_.size()) + "); expected index pairs");
  }
  for (uint32_t i : s.segments_) {
    if (i >= nodes) {
      throw std::invalid_argument("write_setup: segment node index " + std::to_string(i) +
                                  " out of range (the interface has " + std::to_string(nodes) +
                                  " nodes)");
    }
  }
  if (nodes > 0) {
    Handle g = create_group(file, "interface");
    const hsize_t chunk = std::max<hsize_t>(1, 4096 / nodes);
    s.coords_.emplace(g.get(), "coords", std::vector<hsize_t>{nodes, 2}, H5T_IEEE_F64LE,
                      H5T_NATIVE_DOUBLE, chunk);
    write_attribute(s.coords_->id(), "unit", std::string("m"));
    // 1: coords are an axisymmetric run's meridian profile (InterfaceState.meridian), not the
    // whole section; its segments are the m − 1 pairs (k, k + 1).
    write_attribute(g.get(), "meridian", iface.meridian());
    write_uint32(g.get(), "segments", {s.segments_.size() / 2, 2}, s.segments_.data());
  }
  return s;
}

InterfaceSeries InterfaceSeries::open(hid_t file) {
  InterfaceSeries s;
  if (!exists(file, "interface/coords")) return s;
  s.coords_ = AppendableDataset::open(file, "interface/coords", H5T_NATIVE_DOUBLE);
  s.nodes_ = dataset_dims(file, "interface/coords").at(1);
  {
    Handle g(H5Gopen2(file, "interface", H5P_DEFAULT), H5Gclose, "open /interface");
    s.meridian_ = has_attribute(g.get(), "meridian") && read_double_attribute(g.get(), "meridian");
  }
  for (double v : read_doubles(file, "interface/segments")) {
    s.segments_.push_back(static_cast<uint32_t>(v));
  }
  return s;
}

void InterfaceSeries::check(const mushy::v1::InterfaceState& iface, int64_t k) const {
  const size_t nodes = interface_nodes(iface, "append_increment");
  if (nodes > 0 && iface.meridian() != meridian_) {
    throw std::invalid_argument(
        "append_increment: the interface at increment " + std::to_string(k) + " is " +
        (iface.meridian() ? "a meridian profile" : "a whole section") + " but /interface holds " +
        (meridian_ ? "meridian profiles" : "whole sections (protocol version 1 in axisymmetry)") +
        "; a run is continued by the version that wrote it");
  }
  if (nodes != nodes_) {
    throw std::invalid_argument("append_increment: the interface has " + std::to_string(nodes) +
                                " nodes at increment " + std::to_string(k) + "; it had " +
                                std::to_string(nodes_) +
                                " at setup (the stored history needs a fixed node count)");
  }
  if (!iface.segments().empty() && !std::equal(iface.segments().begin(), iface.segments().end(),
                                               segments_.begin(), segments_.end())) {
    throw std::invalid_argument("append_increment: the interface segments changed at increment " +
                                std::to_string(k) + "; they must stay those of the setup");
  }
}

void InterfaceSeries::append(const mushy::v1::InterfaceState& iface) {
  if (coords_) coords_->append(iface.coords().data());
}

}  // namespace mushy::results::internal
