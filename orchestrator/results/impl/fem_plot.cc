#include "orchestrator/results/impl/fem_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "orchestrator/results/impl/snapshot.h"

namespace mushy::results::internal {
namespace {

constexpr double kMm = 1e3;  // plot units per metre
constexpr PlotCanvas::Margins kMargins{80, 140, 60, 75};

}  // namespace

StrainScale strain_scale(const ResultsFile& f) {
  double hi = 0;
  for (const auto& name : f.mesh_names()) {
    for (double e : f.mesh(name).effective_strain) {
      if (std::isfinite(e)) hi = std::max(hi, e);
    }
  }
  return {hi > 0 ? hi : 1.0};
}

PlotCanvas fem_mesh_canvas(const FemMeshData& m, const FrameData* frame) {
  std::vector<double> xs, ys;
  for (size_t i = 0; i < m.nodes(); ++i) {
    const double x = kMm * m.coords[2 * i];
    xs.insert(xs.end(), {x, -x});  // mirrored
    ys.push_back(kMm * m.coords[2 * i + 1]);
  }
  if (frame != nullptr) {
    const size_t vertical = vertical_coord(*frame);  // a 3D frame is drawn as its section y = 0
    for (size_t i = 0; i < frame->count; ++i) {
      const double a = kMm * std::max(frame->semi_axes[2 * i], frame->semi_axes[2 * i + 1]);
      const double x = kMm * frame->coord(i, 0), y = kMm * frame->coord(i, vertical);
      xs.insert(xs.end(), {x - a, x + a});
      ys.insert(ys.end(), {y - a, y + a});
    }
  }
  for (double y : {m.upper_die, m.lower_die}) {
    if (std::isfinite(y)) ys.push_back(kMm * y);
  }
  PlotCanvas c(kPlotWidth, kPlotHeight, kMargins);
  c.set_range_equal_aspect(data_range(xs, 0.04), data_range(ys, 0.06));
  return c;
}

void render_fem_mesh(PlotCanvas& c, const FemMeshData& m, const FrameData* frame, double die_angle,
                     const StrainScale& scale) {
  cairo_t* cr = c.cr();
  c.clip_to_area();
  // Cells, both halves: the stored half and its mirror image x -> -x.
  for (double side : {1.0, -1.0}) {
    for (size_t e = 0; e < m.cell_count(); ++e) {
      cairo_new_path(cr);
      for (size_t v = 0; v < 4; ++v) {
        const uint32_t n = m.cells[4 * e + v];
        cairo_line_to(cr, c.px(side * kMm * m.coords[2 * n]), c.py(kMm * m.coords[2 * n + 1]));
      }
      cairo_close_path(cr);
      set_colour(cr, scale.colour(m.effective_strain[e]));
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0.1, 0.1, 0.1, 0.55);
      cairo_set_line_width(cr, 0.6);
      cairo_stroke(cr);
    }
  }
  // The axis of symmetry.
  cairo_move_to(cr, c.px(0), c.top());
  cairo_line_to(cr, c.px(0), c.bottom());
  set_colour(cr, {0.3, 0.3, 0.3});
  set_dashed(cr, true);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  set_dashed(cr, false);

  if (frame != nullptr) {
    for (size_t i = 0; i < frame->count; ++i) {
      if (!grain_path(c, *frame, i)) continue;  // its ellipse, or in 3D its section y = 0
      set_colour(cr, kGrainNeutral);
      cairo_fill_preserve(cr);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.7);
      cairo_set_line_width(cr, 0.8);
      cairo_stroke(cr);
    }
    if (frame->interface_nodes() > 1) {
      // An axisymmetric run's meridian profile with its mirror image, for display only.
      const std::vector<double> wall = whole_section(frame->interface);
      cairo_new_path(cr);
      for (size_t i = 0; i < wall.size() / 2; ++i)
        cairo_line_to(cr, c.px(kMm * wall[2 * i]), c.py(kMm * wall[2 * i + 1]));
      cairo_close_path(cr);
      set_colour(cr, {0, 0, 0});
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    }
  }
  if (std::isfinite(m.upper_die) && std::isfinite(m.lower_die)) {
    draw_dies(c, m.upper_die, m.lower_die, die_angle);
  }
  c.reset_clip();

  char title[200];
  std::snprintf(title, sizeof title, "FEM mesh at %.1f %% reduction (generation %u, %zu cells%s)",
                100.0 * m.reduction, m.generation, m.cell_count(),
                frame != nullptr && frame->three_d() ? "; grains: section y = 0" : "");
  c.draw_axes(title,
              m.axisymmetric ? "r (mm), axisymmetric section mirrored about the axis"
                             : "x (mm), plane strain, the half mirrored about x = 0",
              m.axisymmetric ? "z (mm)" : "y (mm)", false);
  colour_bar(c, viridis, 0.0, scale.hi, "\u03b5\u0304");
}

}  // namespace mushy::results::internal
