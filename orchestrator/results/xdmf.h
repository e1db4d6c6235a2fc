// The XDMF sidecar that lets ParaView open a results file: one temporal collection over the
// frames (time = reduction, fraction), each frame a spatial collection of the grain centres
// (Polyvertex), the interface (Polyline, when there is one) and the liquid cells (Triangle over the
// grain centres, every cell with its status, when the frame has them); when the file has FEM
// meshes, a second temporal collection "fem" of them (Quadrilateral, XY, cell-centred fields;
// the modelled half x >= 0, mirror it with ParaView's Reflect). Data paths name the .h5 by file
// name only, so the pair can be moved together. Axisymmetric (3D) frames: XYZ geometry, the
// grains with the attributes of an oriented spheroid glyph (axis, quaternion, glyph_scale), the
// liquid cells as tetrahedra, the interface in the plane y = 0 (docs/results_layout.md).
#pragma once

#include <filesystem>

namespace mushy::results {

void write_xdmf(const std::filesystem::path& h5, const std::filesystem::path& xdmf);

}  // namespace mushy::results
