// A grain snapshot: the active liquid cells coloured by pressure, every grain an ellipse (coloured
// by |sin φ|, or a light neutral fill over liquid cells and for discs), the interface or else the
// two dies, the crop rectangle. Private to mushy_results; the layout and the pressure scale are
// exposed so tests can find a grain's pixel and the colour a cell should have.
#pragma once

#include <array>
#include <optional>
#include <string>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/results_file.h"

namespace mushy::results::internal {

// The fill of grains that carry no colour of their own (over liquid cells, or discs).
inline constexpr Rgb kGrainNeutral{0.93, 0.92, 0.89};

// The colour scale of the liquid cells' pressure: diverging (cool_warm, symmetric about 0) when
// the active cells have pressures of both signs, else sequential (viridis) over their range.
struct PressureScale {
  bool diverging = false;
  double lo = 0, hi = 1;  // Pa, the ends of the map
  double unit = 1e6;      // Pa per displayed unit: 1e6 (MPa) or 1e3 (kPa)
  std::string unit_name = "MPa";
  Rgb colour(double pressure) const;
};

// The scale of a frame's active cells (status 0 or 1); none when it has no active cell.
std::optional<PressureScale> pressure_scale(const FrameData& frame);

// The canvas for a frame with its ranges set (equal aspect). Plot units are millimetres:
// a point (x, y) in metres is at pixel (px(1e3 x), py(1e3 y)).
PlotCanvas snapshot_canvas(const FrameData& frame);

// The die faces across the whole plot (a canvas in mm, equal aspect, x = 0 on the axis): flat,
// or inclined by die_angle (rad, positive concave): y = lower + |x| tan θ, y = upper − |x| tan θ.
void draw_dies(PlotCanvas& canvas, double upper_die, double lower_die, double die_angle);

// Draws the frame on a canvas from snapshot_canvas.
void render_snapshot(PlotCanvas& canvas, const FrameData& frame,
                     const std::optional<std::array<double, 4>>& crop);

}  // namespace mushy::results::internal
