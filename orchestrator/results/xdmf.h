// The XDMF sidecars that let ParaView open a results file. Each part is a temporal collection
// (time = reduction, fraction) of Uniform grids, written both to its own file beside the given
// one (results_grains.xdmf, results_interface.xdmf, results_liquid.xdmf, results_fem.xdmf, each
// only when the run has that part) and, all together, to the given file (results.xdmf, one
// top-level grid per part, for a look: ParaView reads it as one block). A filter on a part file
// sees that part alone, so a Glyph with Scale Array = glyph_scale works as it reads
// (docs/results_layout.md).
//   grains: the centres (Polyvertex) with sin_phi, the orientation and glyph_scale (2a, 2b, 2b);
//   interface: a closed Polyline (3D: the section through the axis in the plane y = 0);
//   liquid: every liquid cell with its status (Triangle, 3D Tetrahedron, over the grain centres);
//   fem: the FEM meshes (Quadrilateral, XY, cell fields; the modelled half x >= 0).
// Data paths name the .h5 by file name only, so the files can be moved together.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace mushy::results {

// "grains", "interface", "liquid", "fem", in the order results.xdmf lists them.
const std::vector<std::string>& xdmf_parts();

// The part file beside xdmf: results.xdmf, "grains" -> results_grains.xdmf.
std::filesystem::path xdmf_part_path(const std::filesystem::path& xdmf, const std::string& part);

// Writes xdmf and the part files the run has (removing those it has not); returns the paths.
std::vector<std::filesystem::path> write_xdmf(const std::filesystem::path& h5,
                                              const std::filesystem::path& xdmf);

}  // namespace mushy::results
