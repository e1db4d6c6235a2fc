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

struct FrameData {
  std::string name;  // "frame_0000"
  double reduction = 0;
  uint64_t increment = 0;
  size_t count = 0;
  std::vector<double> position, angle, semi_axes, sin_phi;  // [n,2], [n], [n,2], [n]
  std::vector<double> interface;                            // [m,2]
  double upper_die = 0, lower_die = 0;  // m; NaN when not recorded (no dies, older files)
  double die_angle = 0;                 // rad, the run's (root attribute; 0 when absent)
  // Liquid cells (empty without): three grain indices per cell, pressure (Pa), solid fraction,
  // status 0 interior, 1 free surface, 2 hole, 3 exterior.
  std::vector<uint32_t> liquid_cells;
  std::vector<double> liquid_pressure, liquid_solid_fraction;
  std::vector<uint32_t> liquid_status;
  size_t interface_nodes() const { return interface.size() / 2; }
  size_t liquid_count() const { return liquid_status.size(); }
  // Every grain is a disc (a == b): |sin φ| means nothing then.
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

struct Distribution {
  uint32_t nx = 0, ny = 0;
  std::vector<double> alignment;  // row-major [ny][nx], row 0 at the bottom
  std::vector<double> count;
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
