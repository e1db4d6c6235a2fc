#include "orchestrator/results/impl/frame_series.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/interface_series.h"
#include "orchestrator/results/impl/metrics.h"
#include "orchestrator/results/impl/section.h"

namespace mushy::results::internal {
namespace {

// A repeated field holding `per` values per grain: its size must be count × per, or 0 (absent,
// stored as NaN).
// note: appended inside the parentheses of the message (", dimension 3" for 3D frames).
std::vector<double> per_grain(const google::protobuf::RepeatedField<double>& field, size_t count,
                              size_t per, const char* name, const std::string& note = "") {
  if (field.empty()) return std::vector<double>(count * per, kNaN);
  if (static_cast<size_t>(field.size()) != count * per) {
    throw std::invalid_argument("Frame." + std::string(name) + " has " +
                                std::to_string(field.size()) + " values; expected " +
                                std::to_string(count * per) + " (" + std::to_string(per) +
                                " per grain, count " + std::to_string(count) + note + ") or none");
  }
  return {field.begin(), field.end()};
}

// Frame.dimension: 2 (also 0) plane strain, 3 axisymmetric.
uint32_t frame_dimension(const mushy::v1::Frame& frame) {
  if (frame.dimension() == 0 || frame.dimension() == 2) return 2;
  if (frame.dimension() == 3) return 3;
  throw std::invalid_argument("write_frame: Frame.dimension is " +
                              std::to_string(frame.dimension()) +
                              "; allowed: 2 (or 0) for plane strain, 3 for axisymmetric");
}

// The grain datasets of a plane-strain frame (validated): position, angle, ... major_axis.
std::vector<FrameDataset> grains_2d(const mushy::v1::Frame& frame) {
  const size_t n = frame.count();
  auto position = per_grain(frame.position(), n, 2, "position");
  auto angle = per_grain(frame.angle(), n, 1, "angle");
  auto velocity = per_grain(frame.velocity(), n, 2, "velocity");
  auto omega = per_grain(frame.omega(), n, 1, "omega");
  auto force = per_grain(frame.force(), n, 2, "force");
  auto semi_axes = per_grain(frame.semi_axes(), n, 2, "semi_axes");
  if (n > 0 && (frame.position().empty() || frame.angle().empty() || frame.semi_axes().empty())) {
    throw std::invalid_argument("write_frame: Frame needs position, angle and semi_axes for its " +
                                std::to_string(n) +
                                " grains (velocity, omega and force may be absent)");
  }
  for (const auto& [field, name] :
       {std::pair{&frame.quaternion(), "quaternion"}, std::pair{&frame.axis(), "axis"}}) {
    if (!field->empty()) {
      throw std::invalid_argument(
          "write_frame: Frame." + std::string(name) + " has " + std::to_string(field->size()) +
          " values but Frame.dimension is " + std::to_string(frame.dimension()) +
          " (plane strain); a 3D frame needs dimension = 3");
    }
  }
  // φ is measured from the upsetting direction (y), so |sin φ| = |cos angle| [2.8].
  // glyph_scale as in 3D, (2a, 2b, 2b): a Sphere glyph oriented by major_axis is the ellipse
  // seen from +z (a spheroid of thickness 2b).
  std::vector<double> sin_phi(n), major_axis(3 * n), glyph_scale(3 * n);
  for (size_t i = 0; i < n; ++i) {
    sin_phi[i] = std::abs(std::cos(angle[i]));
    const double a = semi_axes[2 * i], b = semi_axes[2 * i + 1];
    major_axis[3 * i] = a * std::cos(angle[i]);
    major_axis[3 * i + 1] = a * std::sin(angle[i]);
    major_axis[3 * i + 2] = 0.0;
    glyph_scale[3 * i] = 2 * a;
    glyph_scale[3 * i + 1] = 2 * b;
    glyph_scale[3 * i + 2] = 2 * b;
  }
  std::vector<FrameDataset> d;
  d.push_back({"position", {n, 2}, std::move(position)});
  d.push_back({"angle", {n}, std::move(angle)});
  d.push_back({"velocity", {n, 2}, std::move(velocity)});
  d.push_back({"omega", {n}, std::move(omega)});
  d.push_back({"force", {n, 2}, std::move(force)});
  d.push_back({"semi_axes", {n, 2}, std::move(semi_axes)});
  d.push_back({"sin_phi", {n}, std::move(sin_phi)});
  d.push_back({"major_axis", {n, 3}, std::move(major_axis)});
  d.push_back({"glyph_scale", {n, 3}, std::move(glyph_scale)});
  return d;
}

// The grain datasets of an axisymmetric (3D) frame (validated): vectors x, y, z, the orientation
// as quaternion and unit axis (either may be absent: derived from the other), sin_phi and the
// ParaView glyph scale (2a, 2b, 2b).
std::vector<FrameDataset> grains_3d(const mushy::v1::Frame& frame) {
  const size_t n = frame.count();
  const std::string note = ", dimension 3";
  auto position = per_grain(frame.position(), n, 3, "position", note);
  auto velocity = per_grain(frame.velocity(), n, 3, "velocity", note);
  auto omega = per_grain(frame.omega(), n, 3, "omega", note);
  auto force = per_grain(frame.force(), n, 3, "force", note);
  auto semi_axes = per_grain(frame.semi_axes(), n, 2, "semi_axes", note);
  auto quaternion = per_grain(frame.quaternion(), n, 4, "quaternion", note);
  auto axis = per_grain(frame.axis(), n, 3, "axis", note);
  if (!frame.angle().empty()) {
    throw std::invalid_argument("write_frame: Frame.angle has " +
                                std::to_string(frame.angle_size()) +
                                " values but a 3D frame (dimension 3) carries its orientation in "
                                "quaternion and axis; angle must be empty");
  }
  if (n > 0 && (frame.position().empty() || frame.semi_axes().empty() ||
                (frame.quaternion().empty() && frame.axis().empty()))) {
    throw std::invalid_argument(
        "write_frame: a 3D Frame needs position, semi_axes and quaternion or axis (or both) for "
        "its " +
        std::to_string(n) + " grains (velocity, omega and force may be absent)");
  }
  std::vector<double> sin_phi(n), glyph_scale(3 * n);
  for (size_t i = 0; i < n; ++i) {
    Vec3 u;
    if (frame.axis().empty()) {
      const Quaternion q{quaternion[4 * i], quaternion[4 * i + 1], quaternion[4 * i + 2],
                         quaternion[4 * i + 3]};
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(len > 0) || !std::isfinite(len)) {
        throw std::invalid_argument("write_frame: Frame.quaternion of grain " + std::to_string(i) +
                                    " has length " + std::to_string(len) +
                                    "; expected a unit quaternion w, x, y, z");
      }
      u = axis_from_quaternion(q);
    } else {
      u = {axis[3 * i], axis[3 * i + 1], axis[3 * i + 2]};
    }
    const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!(len > 0) || !std::isfinite(len)) {
      throw std::invalid_argument("write_frame: Frame.axis of grain " + std::to_string(i) +
                                  " has length " + std::to_string(len) +
                                  "; expected a unit vector ex, ey, ez");
    }
    for (int c = 0; c < 3; ++c) axis[3 * i + c] = u[c] / len;  // stored unit
    if (frame.quaternion().empty()) {
      const auto q = quaternion_from_axis(u);
      std::copy(q.begin(), q.end(), quaternion.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    sin_phi[i] = sin_phi_3d(u);  // |sin φ| = sqrt(1 − n_z²) [2.8]
    const double a = semi_axes[2 * i], b = semi_axes[2 * i + 1];
    glyph_scale[3 * i] = 2 * a;  // the glyph's x axis is turned onto `axis`
    glyph_scale[3 * i + 1] = 2 * b;
    glyph_scale[3 * i + 2] = 2 * b;
  }
  std::vector<FrameDataset> d;
  d.push_back({"position", {n, 3}, std::move(position)});
  d.push_back({"quaternion", {n, 4}, std::move(quaternion)});
  d.push_back({"axis", {n, 3}, std::move(axis)});
  d.push_back({"velocity", {n, 3}, std::move(velocity)});
  d.push_back({"omega", {n, 3}, std::move(omega)});
  d.push_back({"force", {n, 3}, std::move(force)});
  d.push_back({"semi_axes", {n, 2}, std::move(semi_axes)});
  d.push_back({"sin_phi", {n}, std::move(sin_phi)});
  d.push_back({"glyph_scale", {n, 3}, std::move(glyph_scale)});
  return d;
}

// The liquid cells of a frame, checked: each grain index < grains, a status 0..3 per cell.
LiquidCells liquid_cells(const mushy::v1::LiquidField& field, size_t grains, uint32_t dimension) {
  LiquidCells c;
  if (field.vertices().empty() && field.pressure().empty() && field.solid_fraction().empty() &&
      field.status().empty()) {
    return c;
  }
  const uint32_t per = field.vertices_per_cell() == 0 ? 3 : field.vertices_per_cell();
  if (per != 3 && per != 4) {
    throw std::invalid_argument("write_frame: LiquidField.vertices_per_cell is " +
                                std::to_string(per) +
                                "; allowed: 3 (triangles, also 0) or 4 (tetrahedra)");
  }
  if (per == 4 && dimension != 3) {
    throw std::invalid_argument(
        "write_frame: LiquidField has tetrahedra (vertices_per_cell 4) but the Frame is plane "
        "strain (dimension " +
        std::to_string(dimension) + "); tetrahedra need Frame.dimension = 3");
  }
  if (per == 3 && dimension == 3) {
    throw std::invalid_argument(
        "write_frame: a 3D Frame (dimension 3) has triangle liquid cells (vertices_per_cell " +
        std::to_string(field.vertices_per_cell()) +
        "); its cells must be tetrahedra: vertices_per_cell = 4");
  }
  c.vertices = per;
  if (field.vertices_size() % per != 0) {
    throw std::invalid_argument("write_frame: LiquidField.vertices has " +
                                std::to_string(field.vertices_size()) + " values; expected " +
                                (per == 3 ? "three" : "four") + " grain indices per cell");
  }
  c.count = static_cast<size_t>(field.vertices_size()) / per;
  for (uint32_t v : field.vertices()) {
    if (v >= grains) {
      throw std::invalid_argument("write_frame: LiquidField.vertices names grain " +
                                  std::to_string(v) + "; the frame has " + std::to_string(grains) +
                                  " grains (indices 0.." + std::to_string(grains) + ")");
    }
  }
  auto per_cell = [&c](const google::protobuf::RepeatedField<double>& f, const char* name) {
    if (f.empty()) return std::vector<double>(c.count, kNaN);
    if (static_cast<size_t>(f.size()) != c.count) {
      throw std::invalid_argument("write_frame: LiquidField." + std::string(name) + " has " +
                                  std::to_string(f.size()) + " values; expected one per cell (" +
                                  std::to_string(c.count) + ") or none");
    }
    return std::vector<double>(f.begin(), f.end());
  };
  c.pressure = per_cell(field.pressure(), "pressure");
  c.solid_fraction = per_cell(field.solid_fraction(), "solid_fraction");
  if (static_cast<size_t>(field.status_size()) != c.count) {
    throw std::invalid_argument("write_frame: LiquidField.status has " +
                                std::to_string(field.status_size()) +
                                " values; expected one per cell (" + std::to_string(c.count) +
                                "): 0 interior, 1 free surface, 2 hole, 3 exterior");
  }
  for (uint32_t st : field.status()) {
    if (st > 3) {
      throw std::invalid_argument("write_frame: LiquidField.status " + std::to_string(st) +
                                  " is not a status; allowed: 0 interior, 1 free surface, 2 hole, "
                                  "3 exterior");
    }
    c.status.push_back(static_cast<uint8_t>(st));
    if (st <= 1) ++c.active;
  }
  return c;
}

// /frames/frame_NNNN/liquid of checked cells.
void write_liquid(hid_t frame_group, const LiquidCells& liquid,
                  const mushy::v1::LiquidField& field) {
  Handle lg = create_group(frame_group, "liquid");
  const hid_t l = lg.get();
  write_attribute(l, "count", uint64_t{liquid.count});
  write_attribute(l, "active", uint64_t{liquid.active});
  write_uint32(l, "cells", {liquid.count, liquid.vertices}, field.vertices().data());
  write_doubles(l, "pressure", {liquid.count}, liquid.pressure.data());
  write_doubles(l, "solid_fraction", {liquid.count}, liquid.solid_fraction.data());
  write_uint8(l, "status", {liquid.count}, liquid.status.data());
}

}  // namespace

void FrameSeries::check_content(const mushy::v1::Frame& frame) {
  const uint32_t dimension = frame_dimension(frame);
  (void)(dimension == 3 ? grains_3d(frame) : grains_2d(frame));
  (void)liquid_cells(frame.liquid(), frame.count(), dimension);
}

FrameSeries FrameSeries::open(hid_t file) {
  FrameSeries s;
  if (!exists(file, "frames")) return s;
  for (const auto& name : link_names(file, "frames")) {
    Handle g = open_group(file, "frames/" + name);
    const auto k = static_cast<int64_t>(read_uint64_attribute(g.get(), "increment"));
    s.last_increment_ = std::max(s.last_increment_, k);
    ++s.frames_;
  }
  return s;
}

FrameSeries::Checked FrameSeries::check(const mushy::v1::Frame& frame,
                                        const mushy::v1::InterfaceState& iface) const {
  Checked c;
  c.increment = iface.increment();
  if (c.increment <= last_increment_) {
    throw std::invalid_argument(
        "write_frame: a frame for increment " + std::to_string(c.increment) +
        " comes after one for increment " + std::to_string(last_increment_) +
        (c.increment == 0 ? " (write_setup already stores the packed state as frame_0000)"
                          : " (frames must have increasing increments)"));
  }
  c.dimension = frame_dimension(frame);
  c.grains = c.dimension == 3 ? grains_3d(frame) : grains_2d(frame);
  c.interface_nodes = interface_nodes(iface, "write_frame");
  c.liquid = liquid_cells(frame.liquid(), frame.count(), c.dimension);
  return c;
}

void FrameSeries::write(hid_t file, const Checked& c, const mushy::v1::Frame& frame,
                        const mushy::v1::InterfaceState& iface, double reduction, bool dies_known) {
  const size_t m = c.interface_nodes;
  if (frames_ == 0) create_group(file, "frames");
  char name[32];
  std::snprintf(name, sizeof name, "/frames/frame_%04u", frames_);
  Handle g = create_group(file, name);
  const hid_t id = g.get();
  write_attribute(id, "reduction", reduction);
  write_attribute(id, "increment", static_cast<uint64_t>(c.increment));
  write_attribute(id, "time", iface.time());
  write_attribute(id, "count", uint64_t{frame.count()});
  if (c.dimension == 3) write_attribute(id, "dimension", c.dimension);  // 2D: absent
  for (const auto& d : c.grains) write_doubles(id, d.name, d.dims, d.data.data());
  if (c.dimension == 3) {
    // The section through the axis placed in space, in the plane y = 0: (x, 0, z), for ParaView;
    // the meridian profile mirrored about the axis for display (whole_section), `interface`
    // below keeps the profile as the FEM reported it.
    const std::vector<double> whole = whole_section({iface.coords().begin(), iface.coords().end()});
    const size_t mw = whole.size() / 2;
    std::vector<double> xyz(3 * mw);
    for (size_t i = 0; i < mw; ++i) {
      xyz[3 * i] = whole[2 * i];
      xyz[3 * i + 1] = 0.0;
      xyz[3 * i + 2] = whole[2 * i + 1];
    }
    write_doubles(id, "interface_xyz", {mw, 3}, xyz.data());
  }
  write_doubles(id, "interface", {m, 2}, iface.coords().data());
  write_attribute(id, "upper_die", dies_known ? iface.upper_die() : kNaN);
  write_attribute(id, "lower_die", dies_known ? iface.lower_die() : kNaN);
  if (c.liquid.count > 0) write_liquid(id, c.liquid, frame.liquid());
  ++frames_;
  last_increment_ = c.increment;
}

}  // namespace mushy::results::internal
