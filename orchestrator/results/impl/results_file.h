// Read side of the results file, shared by write_xdmf, write_plots and write_summary.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {

// One /frames/frame_NNNN. Plane strain (dimension 2): position [n,2], angle [n]. Axisymmetric
// (dimension 3): position [n,3] (x, y, z; z the axis), axis [n,3] (unit), quaternion [n,4],
// angle empty. semi_axes [n,2] (a, b) and sin_phi [n] in both.
struct FrameData {
  std::string name;  // "frame_0000"
  double reduction = 0;
  uint64_t increment = 0;
  size_t count = 0;
  uint32_t dimension = 2;  // the frame attribute; absent (older and 2D files) = 2
  std::vector<double> position, angle, semi_axes, sin_phi;
  std::vector<double> axis, quaternion;  // 3D only
  std::vector<double> interface;         // [m,2]; in 3D the section through the axis (x, z)
  double upper_die = 0, lower_die = 0;   // m; NaN when not recorded (no dies, older files)
  double die_angle = 0;                  // rad, the run's (root attribute; 0 when absent)
  // Liquid cells (empty without): vertices_per_cell grain indices per cell (3 triangles in 2D,
  // 4 tetrahedra in 3D), pressure (Pa), solid fraction, status 0 interior, 1 free surface,
  // 2 hole, 3 exterior.
  std::vector<uint32_t> liquid_cells;
  uint32_t vertices_per_cell = 3;
  std::vector<double> liquid_pressure, liquid_solid_fraction;
  std::vector<uint32_t> liquid_status;
  size_t interface_nodes() const { return interface.size() / 2; }
  size_t liquid_count() const { return liquid_status.size(); }
  bool three_d() const { return dimension == 3; }
  // Coordinate c (0 x, 1 y, 2 z) of grain i's centre.
  double coord(size_t i, size_t c) const { return position[dimension * i + c]; }
  // Every grain is a disc (2D) or a sphere (3D), a == b: |sin φ| means nothing then.
  bool all_discs() const;
};

// One /fem/mesh_NNNN: the capsule's modelled half (x >= 0; x is r in axisymmetry).
struct FemMeshData {
  std::string name;  // "mesh_0003"
  uint64_t increment = 0;
  double reduction = 0, time = 0;
  uint32_t generation = 0;
  bool axisymmetric = false;
  double upper_die = 0, lower_die = 0;  // m
  std::vector<double> coords;           // [nodes, 2]
  std::vector<uint32_t> cells;          // [cells, 4], counter-clockwise
  std::vector<double> effective_strain, strain_rate, flow_stress, mean_stress;  // [cells]
  size_t nodes() const { return coords.size() / 2; }
  size_t cell_count() const { return cells.size() / 4; }
};

// In 3D the grid is over (r, z) of the meridian half-plane: x is r, y is z.
struct Distribution {
  uint32_t nx = 0, ny = 0;
  std::vector<double> alignment;  // row-major [ny][nx], row 0 at the bottom
  std::vector<double> count;
  std::vector<double> solid_fraction;  // as alignment; empty when the file has none
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

class ResultsFile {
 public:
  explicit ResultsFile(const std::filesystem::path& h5);

  const std::filesystem::path& path() const { return path_; }
  hid_t id() const { return file_.get(); }
  // Root attribute as text ("" when absent); numbers are formatted.
  std::string attribute(const std::string& name) const;
  double number_attribute(const std::string& object, const std::string& name) const;

  // Rows complete in every series (the length of /metrics/increment).
  size_t rows() const { return rows_; }
  // A /metrics series cut to rows(); empty if the file has no such series.
  std::vector<double> metric(const std::string& name) const;

  std::vector<std::string> frame_names() const;  // sorted
  FrameData frame(const std::string& name) const;

  // The stored FEM meshes, by increment (none for backends without a mesh).
  std::vector<std::string> mesh_names() const;
  FemMeshData mesh(const std::string& name) const;
  // Root attribute die_angle (rad); 0 when absent.
  double die_angle() const;
  // 3 for an axisymmetric run (/setup@dimension, else the first frame's), else 2.
  uint32_t dimension() const;

  // Bytes the datasets under a group take in the file (H5Dget_storage_size, recursive; 0 when
  // the group is absent): what storing the frames (or meshes) costs.
  uint64_t storage_bytes(const std::string& group) const;

  // The distribution of the last complete increment that has one.
  std::optional<Distribution> final_distribution() const;
  // The crop rectangle x0, y0, x1, y1 at an increment, if recorded and finite.
  std::optional<std::array<double, 4>> crop_rectangle(uint64_t increment) const;

 private:
  std::filesystem::path path_;
  Handle file_;
  size_t rows_ = 0;
};

// /metrics/billet_volume divided by its first finite positive value (NaN where absent); all NaN
// when no row has one. Shared by the volume plot and the summary.
std::vector<double> billet_volume_ratio(const ResultsFile& f);

// The die stroke per /metrics row (m): the closing of the die gap since the first row with both
// die positions, (upper - lower)_0 - (upper - lower); NaN where a position is missing. Shared by
// the load-stroke plot and the summary.
std::vector<double> die_stroke(const ResultsFile& f);

}  // namespace mushy::results::internal
