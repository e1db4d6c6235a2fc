// The capsule's FEM mesh of one increment in the results file (/fem/mesh_NNNN): the checks on
// a FemMesh message and the writing of it. Private to mushy_results; layout in
// docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <set>
#include <string>

#include "mushy/v1/mushy.pb.h"

namespace mushy::results::internal {

// True when the state carries a mesh (any node or cell): backends without one send none.
bool has_mesh(const mushy::v1::InterfaceState& iface);

// Throws std::invalid_argument (message prefixed by `where`) unless the mesh has x, y pairs,
// four node indices per cell, each below the node count, and every cell field one value per
// cell or none.
void check_mesh(const mushy::v1::FemMesh& mesh, const std::string& where);

// "mesh_0003" for increment 3 (more digits past 9999).
std::string mesh_name(uint64_t increment);

// Writes /fem/<mesh_name(iface.increment)> (creating /fem) from a checked iface.mesh, with the
// increment, reduction, time and die positions of iface. Absent cell fields are stored as NaN.
void write_mesh(hid_t file, const mushy::v1::InterfaceState& iface);

// The meshes of a file being written: at most one per increment (the orchestrator hands the
// same state to append_increment and write_frame; a later mesh of a stored increment is ignored).
class FemMeshes {
 public:
  // The meshes already in an existing file.
  static FemMeshes open(hid_t file);
  // Whether iface brings a mesh not stored yet; a malformed one throws (check_mesh).
  bool is_new(const mushy::v1::InterfaceState& iface, const std::string& where) const;
  // write_mesh, remembering the increment.
  void store(hid_t file, const mushy::v1::InterfaceState& iface);
  bool empty() const { return increments_.empty(); }

 private:
  std::set<uint64_t> increments_;
};

}  // namespace mushy::results::internal
