// A grain snapshot: every grain an ellipse coloured by |sin φ|, the interface, the crop
// rectangle. Private to mushy_results; the layout function is exposed so tests can find a
// grain's pixel.
#pragma once

#include <array>
#include <optional>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/results_file.h"

namespace mushy::results::internal {

// The canvas for a frame with its ranges set (equal aspect). Plot units are millimetres:
// a point (x, y) in metres is at pixel (px(1e3 x), py(1e3 y)).
PlotCanvas snapshot_canvas(const FrameData& frame);

// Draws the frame on a canvas from snapshot_canvas.
void render_snapshot(PlotCanvas& canvas, const FrameData& frame,
                     const std::optional<std::array<double, 4>>& crop);

}  // namespace mushy::results::internal
