// A grain snapshot: the active liquid cells coloured by pressure, every grain an ellipse (coloured
// by |sin φ|, or a light neutral fill over liquid cells and for discs), the interface or else the
// two dies, the crop rectangle; for a 3D frame the same of its section through the axis (y = 0).
// Private to mushy_results; the layout and the pressure scale are exposed so tests can find a
// grain's pixel and the colour a cell should have.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "orchestrator/results/impl/plot_canvas.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/section.h"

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

// The frame's extent in mm (x, then y: the grains drawn, the interface, the dies), padded 4 %.
std::array<Range, 2> snapshot_extent(const FrameData& frame);

// The canvas for a frame with its ranges set (equal aspect), framed on the frame's own extent:
// 900 px wide, as high as the extent's aspect asks (axes 200 to 900 px high). Plot units are
// millimetres: a point (x, y) in metres is at pixel (px(1e3 x), py(1e3 y)).
PlotCanvas snapshot_canvas(const FrameData& frame);
// A canvas of the given size over the given extent (mm; a movie keeps one for every frame).
PlotCanvas snapshot_canvas(int width, int height, Range x, Range y);

// The die faces across the whole plot (a canvas in mm, equal aspect, x = 0 on the axis): flat,
// or inclined by die_angle (rad, positive concave): y = lower + |x| tan θ, y = upper − |x| tan θ.
void draw_dies(PlotCanvas& canvas, double upper_die, double lower_die, double die_angle);

// The coordinate of a frame's grain centres drawn vertically: y in plane strain, z (the axis) in
// 3D, where the snapshots show the section y = 0 (x horizontal, r with its sign).
inline size_t vertical_coord(const FrameData& frame) {
  return frame.three_d() ? 2 : 1;
}

// The section by y = 0 of grain i of a 3D frame (its exact ellipse); none when the plane misses
// it or its semi-axes are not positive.
std::optional<Ellipse> grain_section(const FrameData& frame, size_t i);

// Sets the cairo path (pixel space) of grain i as the snapshots draw it: its ellipse in 2D, its
// section by y = 0 in 3D. False, with no path, when there is nothing to draw.
bool grain_path(const PlotCanvas& canvas, const FrameData& frame, size_t i);

// The section by y = 0 of liquid cell i of a 3D frame, (x, z) in m; empty when not cut.
std::vector<std::array<double, 2>> cell_section(const FrameData& frame, size_t i);

// Draws the frame on a canvas from snapshot_canvas. A 3D frame is drawn as its section y = 0:
// the grains the plane cuts as their exact ellipses, the liquid cells as the polygons the plane
// cuts from the tetrahedra.
void render_snapshot(PlotCanvas& canvas, const FrameData& frame,
                     const std::optional<std::array<double, 4>>& crop);

}  // namespace mushy::results::internal
