#include "orchestrator/results/results_writer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <optional>
#include <set>
#include <stdexcept>
#include <vector>

#include "orchestrator/results/impl/coupling_series.h"
#include "orchestrator/results/impl/fem_mesh.h"
#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/metrics.h"
#include "orchestrator/results/impl/section.h"
#include "orchestrator/results/impl/stored_run.h"

namespace mushy::results {

using internal::AppendableDataset;
using internal::Handle;
using internal::kNaN;
using internal::MetricRow;

namespace {

constexpr uint32_t kLayoutVersion = 1;

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double optional_value(bool has, double value) {
  return has ? value : kNaN;
}

// The setup's interface is increment 0 whatever the reply says.
mushy::v1::InterfaceState at_increment_zero(const mushy::v1::InterfaceState& iface) {
  mushy::v1::InterfaceState s = iface;
  s.set_increment(0);
  return s;
}

// Checks the interface's coordinates are 2D and returns the node count.
size_t interface_nodes(const mushy::v1::InterfaceState& iface, const std::string& where) {
  if (iface.dimension_nodes() != 0 && iface.dimension_nodes() != 2) {
    throw std::invalid_argument(where + ": InterfaceState.dimension_nodes is " +
                                std::to_string(iface.dimension_nodes()) +
                                "; only 2 coordinates per node are stored");
  }
  if (iface.coords_size() % 2 != 0) {
    throw std::invalid_argument(where + ": InterfaceState.coords has " +
                                std::to_string(iface.coords_size()) +
                                " values; expected x, y pairs");
  }
  return static_cast<size_t>(iface.coords_size()) / 2;
}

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

// One dataset of a frame group: name, shape, values.
struct FrameDataset {
  const char* name;
  std::vector<hsize_t> dims;
  std::vector<double> data;
};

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
    internal::Vec3 u;
    if (frame.axis().empty()) {
      const internal::Quaternion q{quaternion[4 * i], quaternion[4 * i + 1], quaternion[4 * i + 2],
                                   quaternion[4 * i + 3]};
      const double len = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(len > 0) || !std::isfinite(len)) {
        throw std::invalid_argument("write_frame: Frame.quaternion of grain " + std::to_string(i) +
                                    " has length " + std::to_string(len) +
                                    "; expected a unit quaternion w, x, y, z");
      }
      u = internal::axis_from_quaternion(q);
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
      const auto q = internal::quaternion_from_axis(u);
      std::copy(q.begin(), q.end(), quaternion.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    sin_phi[i] = internal::sin_phi_3d(u);  // |sin φ| = sqrt(1 − n_z²) [2.8]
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

// The liquid cells of a frame, checked: three (2D triangles) or four (3D tetrahedra) grain
// indices per cell (each < grains), pressure and solid fraction per cell or absent (NaN), a
// status 0..3 per cell.
struct LiquidCells {
  size_t count = 0, active = 0, vertices = 3;
  std::vector<double> pressure, solid_fraction;
  std::vector<uint8_t> status;
};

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

// The liquid cells' columns of a metric row (DemReport.liquid, or PackingReport.liquid at 0 %).
void set_liquid(MetricRow& row, const mushy::v1::LiquidReport& l) {
  row.liquid_cells = l.cells();
  row.liquid_active_cells = l.active();
  row.liquid_free_surface_cells = l.free_surface();
  row.liquid_volume = l.liquid_volume();
  row.billet_volume = l.billet_volume();
  row.liquid_mean_pressure = l.mean_pressure();
  row.liquid_max_pressure = l.max_pressure();
  row.liquid_rebuilds = static_cast<double>(l.rebuilds());
  row.dem_time_triangulation = l.triangulation_time();
  row.dem_time_pressure = l.pressure_time();
}

}  // namespace

struct ResultsWriter::Impl {
  Handle file;
  Handle metrics_group;
  std::vector<AppendableDataset> metrics;  // in the order of kMetricColumns
  std::optional<AppendableDataset> coords;
  size_t nodes = 0;
  std::vector<uint32_t> segments;
  std::optional<AppendableDataset> dist_alignment, dist_count, dist_bounds, dist_solid_fraction;
  uint32_t grid_nx = 0, grid_ny = 0;
  std::optional<AppendableDataset> crop;
  std::optional<internal::CouplingSeries> coupling;
  bool setup_done = false;
  bool setup_dies_known = false;  // the FEM setup reply gave the die positions
  int64_t last_increment = -1;
  int64_t last_frame_increment = -1;
  uint32_t frames = 0;
  uint64_t increments = 0;
  std::set<uint64_t> mesh_increments;  // increments with a /fem/mesh_NNNN
  std::string status;
  int uncaught_at_construction = 0;

  void append_metrics(const MetricRow& row) {
    for (size_t i = 0; i < internal::kMetricColumns.size(); ++i) {
      const double v = row.*(internal::kMetricColumns[i].field);
      metrics[i].append(&v);
    }
  }

  void append_coords(const mushy::v1::InterfaceState& iface) {
    if (coords) coords->append(iface.coords().data());
  }

  // Whether iface brings a mesh not stored yet (checked; throws if malformed). One mesh per
  // increment: the orchestrator hands the same state to append_increment and write_frame.
  bool new_mesh(const mushy::v1::InterfaceState& iface, const std::string& where) const {
    if (!internal::has_mesh(iface)) return false;
    internal::check_mesh(iface.mesh(), where);
    return mesh_increments.count(iface.increment()) == 0;
  }
  void store_mesh(const mushy::v1::InterfaceState& iface) {
    internal::write_mesh(file.get(), iface);
    mesh_increments.insert(iface.increment());
  }

  void write_frame(const mushy::v1::Frame& frame, const mushy::v1::InterfaceState& iface,
                   double reduction, bool dies_known);
};

ResultsWriter::ResultsWriter(const std::filesystem::path& h5, const RunInfo& info)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.uncaught_at_construction = std::uncaught_exceptions();
  if (h5.has_parent_path() && !std::filesystem::exists(h5.parent_path())) {
    throw std::invalid_argument("results: directory " + h5.parent_path().string() +
                                " does not exist");
  }
  m.file = internal::create_file(h5);
  const hid_t root = m.file.get();
  internal::write_attribute(root, "format", std::string("mushy-results"));
  internal::write_attribute(root, "layout_version", kLayoutVersion);
  internal::write_attribute(root, "run_name", info.run_name);
  internal::write_attribute(root, "mode", info.mode);
  internal::write_attribute(root, "fem_backend", info.fem_backend);
  internal::write_attribute(root, "dem_backend", info.dem_backend);
  internal::write_attribute(root, "seed", info.seed);
  internal::write_attribute(root, "software_version", info.software_version);
  internal::write_attribute(root, "created", utc_now_iso8601());
  internal::write_attribute(root, "increments", uint64_t{0});
  m.status = "running";
  internal::write_attribute(root, "status", m.status);
  internal::write_string(root, "case", info.case_text);
  internal::write_string(root, "case_resolved", info.resolved_case);
  internal::write_strings(root, "overrides", info.overrides);
  internal::flush(root);
}

ResultsWriter::ResultsWriter() : impl_(std::make_unique<Impl>()) {}

ResultsWriter ResultsWriter::reopen(const std::filesystem::path& h5, std::uint32_t keep_through) {
  ResultsWriter w;
  Impl& m = *w.impl_;
  m.uncaught_at_construction = std::uncaught_exceptions();
  m.file = internal::open_file_readwrite(h5);
  const hid_t root = m.file.get();
  internal::check_results_file(root, h5);
  const auto complete = internal::complete_increments(root);
  if (keep_through > complete.back()) {
    throw std::runtime_error(h5.string() + ": cannot resume after increment " +
                             std::to_string(keep_through) + "; the file is complete only up to " +
                             std::to_string(complete.back()) +
                             (complete.back() == 0 ? " (setup only)" : ""));
  }
  const auto kept = static_cast<uint64_t>(
      std::upper_bound(complete.begin(), complete.end(), uint64_t{keep_through}) -
      complete.begin());
  internal::remove_after(root, keep_through, kept);

  // The writer's state as append_increment(keep_through) would have left it.
  m.metrics_group = internal::open_group(root, "metrics");
  for (const auto& col : internal::kMetricColumns) {
    if (internal::exists(root, std::string("metrics/") + col.name)) {
      m.metrics.push_back(
          AppendableDataset::open(m.metrics_group.get(), col.name, H5T_NATIVE_DOUBLE));
      continue;
    }
    // A series this file predates: NaN in the rows kept (as for a quantity not measured).
    m.metrics.emplace_back(m.metrics_group.get(), col.name, std::vector<hsize_t>{}, H5T_IEEE_F64LE,
                           H5T_NATIVE_DOUBLE, 256);
    internal::write_attribute(m.metrics.back().id(), "unit", std::string(col.unit));
    for (uint64_t i = 0; i < kept; ++i) m.metrics.back().append(&kNaN);
  }
  if (internal::exists(root, "interface/coords")) {
    m.coords = AppendableDataset::open(root, "interface/coords", H5T_NATIVE_DOUBLE);
    m.nodes = internal::dataset_dims(root, "interface/coords").at(1);
    for (double v : internal::read_doubles(root, "interface/segments")) {
      m.segments.push_back(static_cast<uint32_t>(v));
    }
  }
  if (internal::exists(root, "distribution")) {
    Handle g = internal::open_group(root, "distribution");
    m.grid_nx = static_cast<uint32_t>(internal::read_uint64_attribute(g.get(), "nx"));
    m.grid_ny = static_cast<uint32_t>(internal::read_uint64_attribute(g.get(), "ny"));
    m.dist_alignment = AppendableDataset::open(g.get(), "alignment", H5T_NATIVE_DOUBLE);
    m.dist_count = AppendableDataset::open(g.get(), "count", H5T_NATIVE_UINT32);
    m.dist_bounds = AppendableDataset::open(g.get(), "bounds", H5T_NATIVE_DOUBLE);
    if (internal::exists(g.get(), "solid_fraction")) {
      m.dist_solid_fraction = AppendableDataset::open(g.get(), "solid_fraction", H5T_NATIVE_DOUBLE);
    }
  }
  if (internal::exists(root, "crop/rectangle")) {
    m.crop = AppendableDataset::open(root, "crop/rectangle", H5T_NATIVE_DOUBLE);
  }
  m.coupling = internal::CouplingSeries::open(root);
  if (internal::exists(root, "frames")) {
    for (const auto& name : internal::link_names(root, "frames")) {
      Handle g = internal::open_group(root, "frames/" + name);
      const auto k = static_cast<int64_t>(internal::read_uint64_attribute(g.get(), "increment"));
      m.last_frame_increment = std::max(m.last_frame_increment, k);
      ++m.frames;
    }
  }
  if (internal::exists(root, "fem")) {
    for (const auto& name : internal::link_names(root, "fem")) {
      Handle g = internal::open_group(root, "fem/" + name);
      m.mesh_increments.insert(internal::read_uint64_attribute(g.get(), "increment"));
    }
  }
  m.setup_done = true;
  m.last_increment = keep_through;
  m.increments = kept - 1;
  w.set_status("running");  // flushes
  return w;
}

ResumePoint read_resume_point(const std::filesystem::path& h5) {
  const Handle file = internal::open_file_readonly(h5);
  const hid_t root = file.get();
  internal::check_results_file(root, h5);
  ResumePoint p;
  p.info = internal::read_run_info(root);
  p.status = internal::read_string_attribute(root, "status");
  const auto complete = internal::complete_increments(root);
  p.completed = static_cast<std::uint32_t>(complete.back());
  p.pressures.resize(p.completed);
  if (internal::exists(root, "coupling/increment")) {
    std::vector<hsize_t> dims;
    const auto pressure = internal::read_doubles(root, "coupling/pressure", &dims);
    const auto increment = internal::read_doubles(root, "coupling/increment");
    const size_t width = dims.at(1);
    double previous = 0;
    for (size_t i = 0; i < increment.size() && (i + 1) * width <= pressure.size(); ++i) {
      const double k = increment[i];
      if (!(k > previous && k <= p.completed)) break;  // a record cut short, or after completed
      previous = k;
      const auto first = pressure.begin() + static_cast<std::ptrdiff_t>(i * width);
      p.pressures[static_cast<size_t>(k) - 1].assign(first,
                                                     first + static_cast<std::ptrdiff_t>(width));
    }
  }
  return p;
}

ResultsWriter::~ResultsWriter() {
  if (!impl_ || !impl_->file.valid()) return;
  try {
    if (impl_->status == "running" &&
        std::uncaught_exceptions() > impl_->uncaught_at_construction) {
      set_status("failed: results writer destroyed while an exception was propagating");
    }
  } catch (...) {
    // A destructor must not throw; the file keeps "running", which also reads as unfinished.
  }
}

ResultsWriter::ResultsWriter(ResultsWriter&&) noexcept = default;
ResultsWriter& ResultsWriter::operator=(ResultsWriter&&) noexcept = default;

void ResultsWriter::write_setup(const mushy::v1::SetupReply& fem,
                                const mushy::v1::SetupReply& dem) {
  Impl& m = *impl_;
  if (m.setup_done) throw std::logic_error("ResultsWriter::write_setup called twice");
  const hid_t root = m.file.get();
  // The packed frame is written last; check it first so a bad one leaves the file untouched.
  if (dem.frame().count() > 0) {
    const uint32_t dimension = frame_dimension(dem.frame());
    (void)(dimension == 3 ? grains_3d(dem.frame()) : grains_2d(dem.frame()));
    (void)liquid_cells(dem.frame().liquid(), dem.frame().count(), dimension);
  }

  // Interface: row 0 of the history; segments fixed for the run.
  const auto& iface = fem.interface();
  m.nodes = interface_nodes(iface, "write_setup (FEM interface)");
  const bool setup_mesh = m.new_mesh(iface, "write_setup (FEM interface)");
  m.segments.assign(iface.segments().begin(), iface.segments().end());
  if (m.segments.size() % 2 != 0) {
    throw std::invalid_argument("write_setup: InterfaceState.segments has an odd count (" +
                                std::to_string(m.segments.size()) + "); expected index pairs");
  }
  for (uint32_t s : m.segments) {
    if (s >= m.nodes) {
      throw std::invalid_argument("write_setup: segment node index " + std::to_string(s) +
                                  " out of range (the interface has " + std::to_string(m.nodes) +
                                  " nodes)");
    }
  }
  if (m.nodes > 0) {
    Handle g = internal::create_group(root, "interface");
    const hsize_t chunk = std::max<hsize_t>(1, 4096 / m.nodes);
    m.coords.emplace(g.get(), "coords", std::vector<hsize_t>{m.nodes, 2}, H5T_IEEE_F64LE,
                     H5T_NATIVE_DOUBLE, chunk);
    internal::write_attribute(m.coords->id(), "unit", std::string("m"));
    internal::write_uint32(g.get(), "segments", {m.segments.size() / 2, 2}, m.segments.data());
  }

  // Packing report.
  const auto& p = dem.packing();
  Handle setup = internal::create_group(root, "setup");
  internal::write_attribute(setup.get(), "grain_count", uint64_t{dem.frame().count()});
  // Axisymmetric (3D) runs say so; absent means plane strain (2D files stay as they were).
  if (dem.frame().dimension() == 3) {
    internal::write_attribute(setup.get(), "dimension", uint32_t{3});
  }
  {
    Handle g = internal::create_group(setup.get(), "packing");
    const hid_t id = g.get();
    internal::write_attribute(id, "steps", uint64_t{p.steps()});
    internal::write_attribute(id, "wall_time", p.wall_time());
    internal::write_attribute(id, "max_overlap", p.max_overlap());
    internal::write_attribute(id, "mean_overlap", p.mean_overlap());
    internal::write_attribute(id, "residual_force", p.residual_force());
    internal::write_attribute(id, "solid_fraction", p.solid_fraction());
    internal::write_attribute(id, "alignment", p.alignment());
    internal::write_attribute(id, "converged", p.converged());
    internal::write_attribute(id, "grain_minor_semi_axis", p.grain_minor_semi_axis());
    internal::write_attribute(id, "time_step", p.time_step());
    internal::write_attribute(id, "critical_time_step", p.critical_time_step());
  }

  // Metric series, row 0: what the packed state tells; the rest is NaN.
  m.metrics_group = internal::create_group(root, "metrics");
  for (const auto& col : internal::kMetricColumns) {
    m.metrics.emplace_back(m.metrics_group.get(), col.name, std::vector<hsize_t>{}, H5T_IEEE_F64LE,
                           H5T_NATIVE_DOUBLE, 256);
    internal::write_attribute(m.metrics.back().id(), "unit", std::string(col.unit));
  }
  MetricRow row;
  row.increment = 0;
  row.time = iface.time();
  row.reduction = iface.reduction();
  row.alignment = p.alignment();  // [2.8] at 0 %
  row.magnet_pressure = optional_value(iface.has_magnet_pressure(), iface.magnet_pressure());
  row.die_load = optional_value(iface.has_die_load(), iface.die_load());
  if (m.nodes > 0) {
    row.magnet_volume = iface.magnet_volume();
    row.mesh_quality = iface.mesh_quality();
  }
  if (m.nodes > 0 || setup_mesh) row.remeshes = iface.remeshes();
  // Without a capsule the FEM reply may still carry the die positions (no coords).
  m.setup_dies_known = m.nodes > 0 || fem.has_interface();
  if (m.setup_dies_known) {
    row.upper_die = iface.upper_die();
    row.lower_die = iface.lower_die();
  }
  row.max_overlap = p.max_overlap();
  row.mean_overlap = p.mean_overlap();
  row.dem_steps = static_cast<double>(p.steps());
  row.dem_time_step = p.time_step();
  row.solid_fraction = p.solid_fraction();
  if (p.has_liquid()) set_liquid(row, p.liquid());
  // The dies' angle is the case's, fixed for the run [spec 4]; 0 (flat) without an FEM.
  internal::write_attribute(root, "die_angle", iface.die_angle());
  if (setup_mesh) m.store_mesh(at_increment_zero(iface));
  m.append_coords(iface);
  m.append_metrics(row);

  m.setup_done = true;
  m.last_increment = 0;
  internal::flush(root);

  if (dem.frame().count() > 0) {
    m.write_frame(dem.frame(), at_increment_zero(iface), iface.reduction(), m.setup_dies_known);
  }
}

void ResultsWriter::append_increment(const mushy::v1::InterfaceState& iface,
                                     const mushy::v1::DemReport& report, const IncrementTimes& t,
                                     const CouplingRecord* coupling) {
  Impl& m = *impl_;
  if (!m.setup_done) {
    throw std::logic_error("ResultsWriter::append_increment called before write_setup");
  }
  const int64_t k = iface.increment();
  if (report.increment() != iface.increment()) {
    throw std::invalid_argument(
        "append_increment: the DEM report is for increment " + std::to_string(report.increment()) +
        " but the interface for increment " + std::to_string(iface.increment()));
  }
  if (k <= m.last_increment) {
    throw std::invalid_argument("append_increment: increment " + std::to_string(k) +
                                " does not follow increment " + std::to_string(m.last_increment) +
                                " (must increase)");
  }
  const size_t nodes = interface_nodes(iface, "append_increment");
  if (nodes != m.nodes) {
    throw std::invalid_argument("append_increment: the interface has " + std::to_string(nodes) +
                                " nodes at increment " + std::to_string(k) + "; it had " +
                                std::to_string(m.nodes) +
                                " at setup (the stored history needs a fixed node count)");
  }
  if (!iface.segments().empty() && !std::equal(iface.segments().begin(), iface.segments().end(),
                                               m.segments.begin(), m.segments.end())) {
    throw std::invalid_argument("append_increment: the interface segments changed at increment " +
                                std::to_string(k) + "; they must stay those of the setup");
  }
  const bool mesh = m.new_mesh(iface, "append_increment");
  if (!report.crop_rectangle().empty() && report.crop_rectangle_size() != 4) {
    throw std::invalid_argument("append_increment: DemReport.crop_rectangle has " +
                                std::to_string(report.crop_rectangle_size()) +
                                " values; expected x0, y0, x1, y1 or none");
  }
  const auto& d = report.distribution();
  const size_t cells = size_t{d.nx()} * d.ny();
  if (cells > 0 && (static_cast<size_t>(d.alignment_size()) != cells ||
                    static_cast<size_t>(d.count_size()) != cells)) {
    throw std::invalid_argument("append_increment: Distribution is " + std::to_string(d.nx()) +
                                " x " + std::to_string(d.ny()) + " but has " +
                                std::to_string(d.alignment_size()) + " alignment and " +
                                std::to_string(d.count_size()) + " count values");
  }
  if (cells > 0 && !d.solid_fraction().empty() &&
      static_cast<size_t>(d.solid_fraction_size()) != cells) {
    throw std::invalid_argument(
        "append_increment: Distribution is " + std::to_string(d.nx()) + " x " +
        std::to_string(d.ny()) + " but has " + std::to_string(d.solid_fraction_size()) +
        " solid_fraction values; expected one per cell (" + std::to_string(cells) + ") or none");
  }
  if (m.dist_alignment && cells > 0 && (d.nx() != m.grid_nx || d.ny() != m.grid_ny)) {
    throw std::invalid_argument("append_increment: the distribution grid changed from " +
                                std::to_string(m.grid_nx) + " x " + std::to_string(m.grid_ny) +
                                " to " + std::to_string(d.nx()) + " x " + std::to_string(d.ny()));
  }
  if (coupling != nullptr) {
    internal::CouplingSeries::check(*coupling, static_cast<uint64_t>(k),
                                    m.coupling ? m.coupling->width() : 0);
  }

  // Distribution: created at the first non-empty grid, back-filling earlier increments.
  const hid_t root = m.file.get();
  if (!m.dist_alignment && cells > 0) {
    m.grid_nx = d.nx();
    m.grid_ny = d.ny();
    Handle g = internal::create_group(root, "distribution");
    internal::write_attribute(g.get(), "nx", m.grid_nx);
    internal::write_attribute(g.get(), "ny", m.grid_ny);
    const std::vector<hsize_t> grid{m.grid_ny, m.grid_nx};
    m.dist_alignment.emplace(g.get(), "alignment", grid, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 16);
    m.dist_count.emplace(g.get(), "count", grid, H5T_STD_U32LE, H5T_NATIVE_UINT32, 16);
    m.dist_bounds.emplace(g.get(), "bounds", std::vector<hsize_t>{4}, H5T_IEEE_F64LE,
                          H5T_NATIVE_DOUBLE, 64);
    internal::write_attribute(m.dist_bounds->id(), "unit", std::string("m"));
    const std::vector<double> nan_grid(cells, kNaN), nan_bounds(4, kNaN);
    const std::vector<uint32_t> zero_grid(cells, 0);
    for (uint64_t i = 0; i < m.increments; ++i) {
      m.dist_alignment->append(nan_grid.data());
      m.dist_count->append(zero_grid.data());
      m.dist_bounds->append(nan_bounds.data());
    }
  }
  // Solid fraction per cell: created at the first distribution that has it, earlier rows NaN.
  if (m.dist_alignment && !m.dist_solid_fraction && cells > 0 && !d.solid_fraction().empty()) {
    Handle g = internal::open_group(root, "distribution");
    m.dist_solid_fraction.emplace(g.get(), "solid_fraction",
                                  std::vector<hsize_t>{m.grid_ny, m.grid_nx}, H5T_IEEE_F64LE,
                                  H5T_NATIVE_DOUBLE, 16);
    const std::vector<double> nan_grid(cells, kNaN);
    for (hsize_t i = 0; i < m.dist_alignment->rows(); ++i) {
      m.dist_solid_fraction->append(nan_grid.data());
    }
  }
  if (m.dist_solid_fraction) {
    if (cells > 0 && !d.solid_fraction().empty()) {
      m.dist_solid_fraction->append(d.solid_fraction().data());
    } else {
      const std::vector<double> nan_grid(m.dist_solid_fraction->row_size(), kNaN);
      m.dist_solid_fraction->append(nan_grid.data());
    }
  }
  if (m.dist_alignment) {
    if (cells > 0) {
      m.dist_alignment->append(d.alignment().data());
      m.dist_count->append(d.count().data());
      const double bounds[4] = {d.x0(), d.y0(), d.x1(), d.y1()};
      m.dist_bounds->append(bounds);
    } else {
      const std::vector<double> nan_grid(m.dist_alignment->row_size(), kNaN), nan_bounds(4, kNaN);
      const std::vector<uint32_t> zero_grid(m.dist_alignment->row_size(), 0);
      m.dist_alignment->append(nan_grid.data());
      m.dist_count->append(zero_grid.data());
      m.dist_bounds->append(nan_bounds.data());
    }
  }

  if (!m.crop) {
    Handle g = internal::create_group(root, "crop");
    m.crop.emplace(g.get(), "rectangle", std::vector<hsize_t>{4}, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                   64);
    internal::write_attribute(m.crop->id(), "unit", std::string("m"));
  }
  const double none[4] = {kNaN, kNaN, kNaN, kNaN};
  m.crop->append(report.crop_rectangle().empty() ? none : report.crop_rectangle().data());

  MetricRow row;
  row.increment = static_cast<double>(k);
  row.time = iface.time();
  row.reduction = iface.reduction();
  row.alignment = report.alignment();                  // [2.8]
  row.alignment_cropped = report.alignment_cropped();  // [3.3]
  row.crop_loss = report.crop_loss();                  // [3.1]
  row.magnet_pressure = optional_value(iface.has_magnet_pressure(), iface.magnet_pressure());
  row.die_load = optional_value(iface.has_die_load(), iface.die_load());
  if (m.nodes > 0) {  // without a capsule the state has only the die positions
    row.magnet_volume = iface.magnet_volume();
    row.mesh_quality = iface.mesh_quality();
  }
  if (m.nodes > 0 || !m.mesh_increments.empty() || mesh) row.remeshes = iface.remeshes();
  row.upper_die = iface.upper_die();
  row.lower_die = iface.lower_die();
  row.mean_interface_pressure = report.mean_interface_pressure();
  row.interface_force = report.interface_force();
  if (report.has_liquid_pressure()) {
    row.contact_pressure = report.contact_pressure();
    row.cavity_liquid_pressure = report.liquid_pressure();
    row.cavity_liquid_volume = report.liquid_volume();
  }
  row.kinetic_energy = report.kinetic_energy();
  row.elastic_energy = report.elastic_energy();
  row.energy_ratio = report.energy_ratio();
  row.inertial_number = report.inertial_number();
  row.contacts = report.contacts();
  row.wall_contacts = report.wall_contacts();
  row.max_overlap = report.max_overlap();
  row.mean_overlap = report.mean_overlap();
  row.contact_failures = static_cast<double>(report.contact_failures());
  row.contact_evaluations = static_cast<double>(report.contact_evaluations());
  row.drag_guard_hits = static_cast<double>(report.drag_guard_hits());
  row.dem_steps = static_cast<double>(report.steps());
  row.dem_time_step = report.time_step();
  row.solid_fraction = report.solid_fraction();
  row.wall_fem = t.fem;
  row.wall_dem = t.dem;
  row.wall_transport = t.transport;
  row.wall_total = t.total;
  row.dem_time_neighbour = report.timings().neighbour();
  row.dem_time_contact = report.timings().contact();
  row.dem_time_liquid = report.timings().liquid();
  row.dem_time_integrate = report.timings().integrate();
  row.dem_time_total = report.timings().total();
  row.dem_time = report.time();
  if (report.has_liquid()) set_liquid(row, report.liquid());
  if (coupling != nullptr) {
    row.coupling_iterations = coupling->iterations;
    row.coupling_pressure_residual = coupling->pressure_residual;
    row.coupling_displacement_change = coupling->displacement_change;
    row.coupling_converged = coupling->converged ? 1.0 : 0.0;
    row.coupling_pressure = internal::mean_pressure(*coupling);
    if (!m.coupling) {
      m.coupling = internal::CouplingSeries::create(root, coupling->pressure.size());
    }
    m.coupling->append(static_cast<uint64_t>(k), *coupling);
  }
  if (mesh) m.store_mesh(iface);
  m.append_coords(iface);
  m.append_metrics(row);  // /metrics/increment last: it marks the row complete

  m.last_increment = k;
  ++m.increments;
  internal::write_attribute(root, "increments", m.increments);
  internal::flush(root);
}

void ResultsWriter::write_frame(const mushy::v1::Frame& frame,
                                const mushy::v1::InterfaceState& iface, double reduction) {
  if (!impl_->setup_done) {
    throw std::logic_error("ResultsWriter::write_frame called before write_setup");
  }
  impl_->write_frame(frame, iface, reduction, /*dies_known=*/true);
}

void ResultsWriter::Impl::write_frame(const mushy::v1::Frame& frame,
                                      const mushy::v1::InterfaceState& iface, double reduction,
                                      bool dies_known) {
  const int64_t k = iface.increment();
  if (k <= last_frame_increment) {
    throw std::invalid_argument(
        "write_frame: a frame for increment " + std::to_string(k) +
        " comes after one for increment " + std::to_string(last_frame_increment) +
        (k == 0 ? " (write_setup already stores the packed state as frame_0000)"
                : " (frames must have increasing increments)"));
  }
  const size_t n = frame.count();
  const uint32_t dimension = frame_dimension(frame);
  const auto grains = dimension == 3 ? grains_3d(frame) : grains_2d(frame);
  const size_t m = interface_nodes(iface, "write_frame");
  const LiquidCells liquid = liquid_cells(frame.liquid(), n, dimension);
  const bool mesh = new_mesh(iface, "write_frame");

  const hid_t root = file.get();
  if (frames == 0) internal::create_group(root, "frames");
  char name[32];
  std::snprintf(name, sizeof name, "/frames/frame_%04u", frames);
  Handle g = internal::create_group(root, name);
  const hid_t id = g.get();
  internal::write_attribute(id, "reduction", reduction);
  internal::write_attribute(id, "increment", static_cast<uint64_t>(k));
  internal::write_attribute(id, "time", iface.time());
  internal::write_attribute(id, "count", uint64_t{n});
  if (dimension == 3) internal::write_attribute(id, "dimension", dimension);  // 2D: absent
  for (const auto& d : grains) internal::write_doubles(id, d.name, d.dims, d.data.data());
  if (dimension == 3) {
    // The section through the axis placed in space, in the plane y = 0: (x, 0, z), for ParaView.
    std::vector<double> xyz(3 * m);
    for (size_t i = 0; i < m; ++i) {
      xyz[3 * i] = iface.coords(static_cast<int>(2 * i));
      xyz[3 * i + 1] = 0.0;
      xyz[3 * i + 2] = iface.coords(static_cast<int>(2 * i + 1));
    }
    internal::write_doubles(id, "interface_xyz", {m, 3}, xyz.data());
  }
  internal::write_doubles(id, "interface", {m, 2}, iface.coords().data());
  internal::write_attribute(id, "upper_die", dies_known ? iface.upper_die() : kNaN);
  internal::write_attribute(id, "lower_die", dies_known ? iface.lower_die() : kNaN);
  if (liquid.count > 0) {
    Handle lg = internal::create_group(id, "liquid");
    const hid_t l = lg.get();
    internal::write_attribute(l, "count", uint64_t{liquid.count});
    internal::write_attribute(l, "active", uint64_t{liquid.active});
    internal::write_uint32(l, "cells", {liquid.count, liquid.vertices},
                           frame.liquid().vertices().data());
    internal::write_doubles(l, "pressure", {liquid.count}, liquid.pressure.data());
    internal::write_doubles(l, "solid_fraction", {liquid.count}, liquid.solid_fraction.data());
    internal::write_uint8(l, "status", {liquid.count}, liquid.status.data());
  }

  if (mesh) store_mesh(iface);

  ++frames;
  last_frame_increment = k;
  internal::flush(root);
}

void ResultsWriter::set_status(const std::string& status) {
  if (status != "running" && status != "completed" && !status.starts_with("failed: ")) {
    throw std::invalid_argument("set_status: \"" + status +
                                "\" is not a status; use \"running\", \"completed\" or "
                                "\"failed: <message>\"");
  }
  internal::write_attribute(impl_->file.get(), "status", status);
  impl_->status = status;
  internal::flush(impl_->file.get());
}

}  // namespace mushy::results
