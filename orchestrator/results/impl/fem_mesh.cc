#include "orchestrator/results/impl/fem_mesh.h"

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/metrics.h"

namespace mushy::results::internal {
namespace {

// The cell fields of FemMesh with their units, in the order stored.
struct CellField {
  const char* name;
  const char* unit;
  const google::protobuf::RepeatedField<double>& (mushy::v1::FemMesh::*get)() const;
};
constexpr CellField kCellFields[] = {
    {"effective_strain", "1", &mushy::v1::FemMesh::effective_strain},
    {"strain_rate", "1/s", &mushy::v1::FemMesh::strain_rate},
    {"flow_stress", "Pa", &mushy::v1::FemMesh::flow_stress},
    {"mean_stress", "Pa", &mushy::v1::FemMesh::mean_stress},
};

void set_unit(hid_t loc, const std::string& dataset, const char* unit) {
  Handle d = open_dataset(loc, dataset);
  write_attribute(d.get(), "unit", std::string(unit));
}

}  // namespace

bool has_mesh(const mushy::v1::InterfaceState& iface) {
  return iface.has_mesh() && (!iface.mesh().coords().empty() || !iface.mesh().cells().empty());
}

void check_mesh(const mushy::v1::FemMesh& mesh, const std::string& where) {
  if (mesh.coords_size() % 2 != 0) {
    throw std::invalid_argument(where + ": FemMesh.coords has " +
                                std::to_string(mesh.coords_size()) +
                                " values; expected x, y pairs");
  }
  const size_t nodes = static_cast<size_t>(mesh.coords_size()) / 2;
  if (mesh.cells_size() % 4 != 0 || mesh.cells().empty()) {
    throw std::invalid_argument(where + ": FemMesh.cells has " + std::to_string(mesh.cells_size()) +
                                " values; expected 4 node indices per quadrilateral, at least one");
  }
  const size_t cells = static_cast<size_t>(mesh.cells_size()) / 4;
  for (uint32_t v : mesh.cells()) {
    if (v >= nodes) {
      throw std::invalid_argument(where + ": FemMesh.cells names node " + std::to_string(v) +
                                  "; the mesh has " + std::to_string(nodes) +
                                  " nodes (indices 0.." + std::to_string(nodes) + ")");
    }
  }
  for (const auto& f : kCellFields) {
    const auto& values = (mesh.*f.get)();
    if (!values.empty() && static_cast<size_t>(values.size()) != cells) {
      throw std::invalid_argument(
          where + ": FemMesh." + f.name + " has " + std::to_string(values.size()) +
          " values; expected one per cell (" + std::to_string(cells) + ") or none");
    }
  }
}

std::string mesh_name(uint64_t increment) {
  char name[32];
  std::snprintf(name, sizeof name, "mesh_%04llu", static_cast<unsigned long long>(increment));
  return name;
}

void write_mesh(hid_t file, const mushy::v1::InterfaceState& iface) {
  const auto& mesh = iface.mesh();
  const size_t nodes = static_cast<size_t>(mesh.coords_size()) / 2;
  const size_t cells = static_cast<size_t>(mesh.cells_size()) / 4;
  if (!exists(file, "fem")) create_group(file, "fem");
  Handle g = create_group(file, "/fem/" + mesh_name(iface.increment()));
  const hid_t id = g.get();
  write_attribute(id, "increment", uint64_t{iface.increment()});
  write_attribute(id, "reduction", iface.reduction());
  write_attribute(id, "time", iface.time());
  write_attribute(id, "generation", uint32_t{mesh.generation()});
  write_attribute(id, "axisymmetric", mesh.axisymmetric());
  write_attribute(id, "upper_die", iface.upper_die());
  write_attribute(id, "lower_die", iface.lower_die());
  write_doubles(id, "coords", {nodes, 2}, mesh.coords().data());
  set_unit(id, "coords", "m");
  write_uint32(id, "cells", {cells, 4}, mesh.cells().data());
  for (const auto& f : kCellFields) {
    const auto& values = (mesh.*f.get)();
    const std::vector<double> stored = values.empty()
                                           ? std::vector<double>(cells, kNaN)
                                           : std::vector<double>(values.begin(), values.end());
    write_doubles(id, f.name, {cells}, stored.data());
    set_unit(id, f.name, f.unit);
  }
}

FemMeshes FemMeshes::open(hid_t file) {
  FemMeshes m;
  if (!exists(file, "fem")) return m;
  for (const auto& name : link_names(file, "fem")) {
    Handle g = open_group(file, "fem/" + name);
    m.increments_.insert(read_uint64_attribute(g.get(), "increment"));
  }
  return m;
}

bool FemMeshes::is_new(const mushy::v1::InterfaceState& iface, const std::string& where) const {
  if (!has_mesh(iface)) return false;
  check_mesh(iface.mesh(), where);
  return increments_.count(iface.increment()) == 0;
}

void FemMeshes::store(hid_t file, const mushy::v1::InterfaceState& iface) {
  write_mesh(file, iface);
  increments_.insert(iface.increment());
}

}  // namespace mushy::results::internal
