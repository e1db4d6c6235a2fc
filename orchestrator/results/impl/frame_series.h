// The grain-state snapshots of a results file (/frames/frame_NNNN, with their liquid cells):
// the checks on a Frame and the writing of one. Private to mushy_results; layout in
// docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <vector>

#include "mushy/v1/mushy.pb.h"

namespace mushy::results::internal {

// One dataset of a frame group: name, shape, values.
struct FrameDataset {
  const char* name;
  std::vector<hsize_t> dims;
  std::vector<double> data;
};

// The liquid cells of a frame, checked: three (2D triangles) or four (3D tetrahedra) grain
// indices per cell, pressure and solid fraction per cell (NaN when absent), a status per cell.
struct LiquidCells {
  size_t count = 0, active = 0, vertices = 3;
  std::vector<double> pressure, solid_fraction;
  std::vector<uint8_t> status;
};

class FrameSeries {
 public:
  // A frame checked against the series and the layout, ready to be written.
  struct Checked {
    int64_t increment = 0;
    uint32_t dimension = 2;
    std::vector<FrameDataset> grains;
    size_t interface_nodes = 0;
    LiquidCells liquid;
  };

  // Throws std::invalid_argument (naming the field, the count found and the count expected)
  // unless the frame's grains and liquid cells can be stored.
  static void check_content(const mushy::v1::Frame& frame);

  // The frames of an existing file: their count and the last increment.
  static FrameSeries open(hid_t file);

  // check_content, and iface.increment after the previous frame's, and the interface's
  // coordinates; throws std::invalid_argument otherwise.
  Checked check(const mushy::v1::Frame& frame, const mushy::v1::InterfaceState& iface) const;

  // Writes /frames/frame_NNNN (creating /frames) with the interface polygon of iface and its
  // die positions (NaN unless dies_known).
  void write(hid_t file, const Checked& c, const mushy::v1::Frame& frame,
             const mushy::v1::InterfaceState& iface, double reduction, bool dies_known);

 private:
  uint32_t frames_ = 0;
  int64_t last_increment_ = -1;
};

}  // namespace mushy::results::internal
