// The figure of one stored FEM mesh (fem_mesh_RRR.png): the deformed capsule mirrored about the
// axis x = 0 to the full width (the grains fill the whole cavity), cells filled by effective
// strain, the grains and the cavity wall of the frame at that increment over the cavity, the
// dies. Private to mushy_results; the layout and the colour scale are exposed for the tests.
#pragma once

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/results_file.h"

namespace mushy::results::internal {

// Effective strain on viridis over [0, hi]; hi is the largest ε̄ of all the run's meshes, so the
// figures of one run compare. NaN is grey.
struct StrainScale {
  double hi = 1;
  Rgb colour(double strain) const { return viridis(strain / hi); }
};
StrainScale strain_scale(const ResultsFile& f);

// The canvas for a mesh (and the frame drawn over it, if any) with its ranges set (equal
// aspect, millimetres: a point (x, y) in metres is at pixel (px(1e3 x), py(1e3 y))).
PlotCanvas fem_mesh_canvas(const FemMeshData& mesh, const FrameData* frame);

void render_fem_mesh(PlotCanvas& canvas, const FemMeshData& mesh, const FrameData* frame,
                     double die_angle, const StrainScale& scale);

}  // namespace mushy::results::internal
