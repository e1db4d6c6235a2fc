#include "orchestrator/results/impl/results_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mushy::results::internal {

ResultsFile::ResultsFile(const std::filesystem::path& h5)
    : path_(h5), file_(open_file_readonly(h5)) {
  if (!exists(id(), "metrics/increment")) {
    throw std::runtime_error(h5.string() +
                             " is not a mushy results file with a setup (no /metrics/increment)");
  }
  rows_ = dataset_dims(id(), "metrics/increment").at(0);
}

std::string ResultsFile::attribute(const std::string& name) const {
  if (!has_attribute(id(), name)) return "";
  Handle attr(H5Aopen(id(), name.c_str(), H5P_DEFAULT), H5Aclose, "open attribute " + name);
  Handle type(H5Aget_type(attr.get()), H5Tclose, "type of attribute " + name);
  if (H5Tget_class(type.get()) == H5T_STRING) return read_string_attribute(id(), name);
  const double v = read_double_attribute(id(), name);
  char buf[64];
  if (H5Tget_class(type.get()) == H5T_INTEGER) {
    std::snprintf(buf, sizeof buf, "%llu", static_cast<unsigned long long>(v));
  } else {
    std::snprintf(buf, sizeof buf, "%.6g", v);
  }
  return buf;
}

double ResultsFile::number_attribute(const std::string& object, const std::string& name) const {
  if (!exists(id(), object)) return std::nan("");
  Handle obj(H5Oopen(id(), object.c_str(), H5P_DEFAULT), H5Oclose, "open " + object);
  if (!has_attribute(obj.get(), name)) return std::nan("");
  return read_double_attribute(obj.get(), name);
}

std::vector<double> ResultsFile::metric(const std::string& name) const {
  const std::string path = "metrics/" + name;
  if (!exists(id(), path)) return {};
  auto v = read_doubles(id(), path);
  v.resize(std::min(v.size(), rows_), std::nan(""));
  return v;
}

std::vector<std::string> ResultsFile::frame_names() const {
  if (!exists(id(), "frames")) return {};
  return link_names(id(), "frames");
}

FrameData ResultsFile::frame(const std::string& name) const {
  FrameData f;
  f.name = name;
  Handle g = open_group(id(), "frames/" + name);
  f.reduction = read_double_attribute(g.get(), "reduction");
  f.increment = static_cast<uint64_t>(read_double_attribute(g.get(), "increment"));
  if (has_attribute(g.get(), "dimension")) {
    f.dimension = static_cast<uint32_t>(read_uint64_attribute(g.get(), "dimension"));
  }
  if (f.dimension != 2 && f.dimension != 3) {
    throw std::runtime_error(path_.string() + ": /frames/" + name + " has dimension " +
                             std::to_string(f.dimension) + "; this mushy reads 2 and 3");
  }
  std::vector<hsize_t> dims;
  f.position = read_doubles(g.get(), "position", &dims);
  f.count = dims.empty() ? 0 : dims[0];
  f.semi_axes = read_doubles(g.get(), "semi_axes");
  f.sin_phi = read_doubles(g.get(), "sin_phi");
  f.interface = read_doubles(g.get(), "interface");
  bool consistent = f.position.size() == f.dimension * f.count &&
                    f.semi_axes.size() == 2 * f.count && f.sin_phi.size() == f.count;
  if (f.three_d()) {
    f.axis = read_doubles(g.get(), "axis");
    f.quaternion = read_doubles(g.get(), "quaternion");
    consistent = consistent && f.axis.size() == 3 * f.count && f.quaternion.size() == 4 * f.count;
  } else {
    f.angle = read_doubles(g.get(), "angle");
    consistent = consistent && f.angle.size() == f.count;
  }
  if (!consistent) {
    throw std::runtime_error(path_.string() + ": /frames/" + name +
                             " has datasets of inconsistent lengths");
  }
  f.upper_die = has_attribute(g.get(), "upper_die") ? read_double_attribute(g.get(), "upper_die")
                                                    : std::nan("");
  f.lower_die = has_attribute(g.get(), "lower_die") ? read_double_attribute(g.get(), "lower_die")
                                                    : std::nan("");
  f.die_angle = die_angle();
  if (exists(g.get(), "liquid/cells")) {
    Handle l = open_group(g.get(), "liquid");
    std::vector<hsize_t> cell_dims;
    const auto cells = read_doubles(l.get(), "cells", &cell_dims);
    const auto status = read_doubles(l.get(), "status");
    f.liquid_pressure = read_doubles(l.get(), "pressure");
    f.liquid_solid_fraction = read_doubles(l.get(), "solid_fraction");
    f.vertices_per_cell = cell_dims.size() == 2 ? static_cast<uint32_t>(cell_dims[1]) : 0;
    const size_t m = status.size();
    if (f.vertices_per_cell != (f.three_d() ? 4u : 3u) || cells.size() != f.vertices_per_cell * m ||
        f.liquid_pressure.size() != m || f.liquid_solid_fraction.size() != m) {
      throw std::runtime_error(path_.string() + ": /frames/" + name +
                               "/liquid has datasets of inconsistent lengths");
    }
    for (double v : cells) {
      if (!(v >= 0 && v < static_cast<double>(f.count))) {
        throw std::runtime_error(path_.string() + ": /frames/" + name +
                                 "/liquid/cells names a grain outside 0.." +
                                 std::to_string(f.count));
      }
      f.liquid_cells.push_back(static_cast<uint32_t>(v));
    }
    for (double v : status) f.liquid_status.push_back(static_cast<uint32_t>(v));
  }
  return f;
}

std::vector<std::string> ResultsFile::mesh_names() const {
  std::vector<std::pair<uint64_t, std::string>> found;
  if (!exists(id(), "fem")) return {};
  Handle g = open_group(id(), "fem");
  for (const auto& name : link_names(id(), "fem")) {
    if (!name.starts_with("mesh_")) continue;
    Handle m = open_group(g.get(), name);
    found.emplace_back(static_cast<uint64_t>(read_double_attribute(m.get(), "increment")), name);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& [k, name] : found) names.push_back(std::move(name));
  return names;
}

FemMeshData ResultsFile::mesh(const std::string& name) const {
  FemMeshData m;
  m.name = name;
  Handle g = open_group(id(), "fem/" + name);
  m.increment = static_cast<uint64_t>(read_double_attribute(g.get(), "increment"));
  m.reduction = read_double_attribute(g.get(), "reduction");
  m.time = read_double_attribute(g.get(), "time");
  m.generation = static_cast<uint32_t>(read_double_attribute(g.get(), "generation"));
  m.axisymmetric = read_double_attribute(g.get(), "axisymmetric") != 0;
  m.upper_die = read_double_attribute(g.get(), "upper_die");
  m.lower_die = read_double_attribute(g.get(), "lower_die");
  m.coords = read_doubles(g.get(), "coords");
  const auto cells = read_doubles(g.get(), "cells");
  m.effective_strain = read_doubles(g.get(), "effective_strain");
  m.strain_rate = read_doubles(g.get(), "strain_rate");
  m.flow_stress = read_doubles(g.get(), "flow_stress");
  m.mean_stress = read_doubles(g.get(), "mean_stress");
  const size_t nc = cells.size() / 4;
  if (cells.size() % 4 != 0 || m.coords.size() % 2 != 0 || m.effective_strain.size() != nc ||
      m.strain_rate.size() != nc || m.flow_stress.size() != nc || m.mean_stress.size() != nc) {
    throw std::runtime_error(path_.string() + ": /fem/" + name +
                             " has datasets of inconsistent lengths");
  }
  for (double v : cells) {
    if (!(v >= 0 && v < static_cast<double>(m.nodes()))) {
      throw std::runtime_error(path_.string() + ": /fem/" + name +
                               "/cells names a node outside 0.." + std::to_string(m.nodes()));
    }
    m.cells.push_back(static_cast<uint32_t>(v));
  }
  return m;
}

double ResultsFile::die_angle() const {
  return has_attribute(id(), "die_angle") ? read_double_attribute(id(), "die_angle") : 0.0;
}

uint32_t ResultsFile::dimension() const {
  if (exists(id(), "setup")) {
    Handle g = open_group(id(), "setup");
    if (has_attribute(g.get(), "dimension")) {
      return static_cast<uint32_t>(read_uint64_attribute(g.get(), "dimension"));
    }
  }
  const auto names = frame_names();
  if (names.empty()) return 2;
  Handle g = open_group(id(), "frames/" + names.front());
  return has_attribute(g.get(), "dimension")
             ? static_cast<uint32_t>(read_uint64_attribute(g.get(), "dimension"))
             : 2;
}

bool FrameData::all_discs() const {
  if (count == 0) return false;
  for (size_t i = 0; i < count; ++i) {
    const double a = semi_axes[2 * i], b = semi_axes[2 * i + 1];
    if (!(std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)))) return false;
  }
  return true;
}

std::optional<Distribution> ResultsFile::final_distribution() const {
  if (!exists(id(), "distribution/alignment")) return std::nullopt;
  Distribution d;
  Handle g = open_group(id(), "distribution");
  d.nx = static_cast<uint32_t>(read_double_attribute(g.get(), "nx"));
  d.ny = static_cast<uint32_t>(read_double_attribute(g.get(), "ny"));
  std::vector<hsize_t> dims;
  const auto alignment = read_doubles(g.get(), "alignment", &dims);
  const auto count = read_doubles(g.get(), "count");
  const auto bounds = read_doubles(g.get(), "bounds");
  const size_t cells = size_t{d.nx} * d.ny;
  // Row j belongs to metrics row j + 1; only rows complete in /metrics count.
  const size_t rows = std::min<size_t>(dims.at(0), rows_ > 0 ? rows_ - 1 : 0);
  for (size_t j = rows; j-- > 0;) {
    const auto first = alignment.begin() + static_cast<std::ptrdiff_t>(j * cells);
    if (std::none_of(first, first + static_cast<std::ptrdiff_t>(cells),
                     [](double v) { return std::isfinite(v); })) {
      continue;
    }
    d.alignment.assign(first, first + static_cast<std::ptrdiff_t>(cells));
    d.count.assign(count.begin() + static_cast<std::ptrdiff_t>(j * cells),
                   count.begin() + static_cast<std::ptrdiff_t>((j + 1) * cells));
    if (exists(g.get(), "solid_fraction")) {
      const auto sf = read_doubles(g.get(), "solid_fraction");
      if (sf.size() >= (j + 1) * cells) {
        d.solid_fraction.assign(sf.begin() + static_cast<std::ptrdiff_t>(j * cells),
                                sf.begin() + static_cast<std::ptrdiff_t>((j + 1) * cells));
      }
    }
    d.x0 = bounds[4 * j];
    d.y0 = bounds[4 * j + 1];
    d.x1 = bounds[4 * j + 2];
    d.y1 = bounds[4 * j + 3];
    return d;
  }
  return std::nullopt;
}

std::optional<std::array<double, 4>> ResultsFile::crop_rectangle(uint64_t increment) const {
  if (!exists(id(), "crop/rectangle")) return std::nullopt;
  const auto inc = metric("increment");
  const auto rect = read_doubles(id(), "crop/rectangle");
  for (size_t i = 1; i < inc.size(); ++i) {
    if (inc[i] != static_cast<double>(increment)) continue;
    const size_t j = i - 1;  // crop rows start at the first increment
    if (4 * j + 3 >= rect.size()) return std::nullopt;
    std::array<double, 4> r{rect[4 * j], rect[4 * j + 1], rect[4 * j + 2], rect[4 * j + 3]};
    if (std::all_of(r.begin(), r.end(), [](double v) { return std::isfinite(v); })) return r;
    return std::nullopt;
  }
  return std::nullopt;
}

std::vector<double> billet_volume_ratio(const ResultsFile& f) {
  auto v = f.metric("billet_volume");
  const auto first =
      std::find_if(v.begin(), v.end(), [](double x) { return std::isfinite(x) && x > 0; });
  const double v0 = first == v.end() ? std::nan("") : *first;
  for (double& x : v) x /= v0;
  return v;
}

std::vector<double> die_stroke(const ResultsFile& f) {
  const auto upper = f.metric("upper_die"), lower = f.metric("lower_die");
  std::vector<double> stroke(upper.size(), std::nan(""));
  double gap0 = std::nan("");
  for (size_t i = 0; i < std::min(upper.size(), lower.size()); ++i) {
    const double gap = upper[i] - lower[i];
    if (!std::isfinite(gap)) continue;
    if (!std::isfinite(gap0)) gap0 = gap;
    stroke[i] = gap0 - gap;
  }
  return stroke;
}

namespace {

// Datasets' storage under an object, recursively (H5Oopen + H5Iget_type: the same in HDF5 1.10
// and 1.12).
uint64_t bytes_under(hid_t loc, const std::string& path) {
  const hid_t obj = H5Oopen(loc, path.c_str(), H5P_DEFAULT);
  if (obj < 0) return 0;
  uint64_t total = 0;
  const H5I_type_t type = H5Iget_type(obj);
  if (type == H5I_DATASET) total = H5Dget_storage_size(obj);
  H5Oclose(obj);
  if (type == H5I_GROUP) {
    for (const auto& name : link_names(loc, path)) total += bytes_under(loc, path + "/" + name);
  }
  return total;
}

}  // namespace

uint64_t ResultsFile::storage_bytes(const std::string& group) const {
  return exists(id(), group) ? bytes_under(id(), group) : 0;
}

}  // namespace mushy::results::internal
