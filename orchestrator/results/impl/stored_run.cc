#include "orchestrator/results/impl/stored_run.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>

#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {
namespace {

constexpr uint32_t kLayoutVersion = 1;

// The increment attribute of a frame or mesh group; none when the writer died before it.
std::optional<uint64_t> group_increment(hid_t group) {
  if (!has_attribute(group, "increment")) return std::nullopt;
  return read_uint64_attribute(group, "increment");
}

// Whether the writer finished a frame group: write_frame stores the die positions after every
// grain dataset, then the liquid cells (status last).
bool frame_complete(hid_t g) {
  if (!exists(g, "interface") || !has_attribute(g, "lower_die")) return false;
  return !exists(g, "liquid") || exists(g, "liquid/status");
}

// Whether write_mesh finished a mesh group: mean_stress and its unit come last.
bool mesh_complete(hid_t g) {
  if (!exists(g, "mean_stress")) return false;
  Handle d = open_dataset(g, "mean_stress");
  return has_attribute(d.get(), "unit");
}

// Shrinks a dataset along its first axis to `rows` (no-op if it has no more).
void shrink(hid_t loc, const std::string& name, hsize_t rows) {
  auto dims = dataset_dims(loc, name);
  if (dims.empty() || dims[0] <= rows) return;
  dims[0] = rows;
  Handle d = open_dataset(loc, name);
  check(H5Dset_extent(d.get(), dims.data()), "shrink " + name);
}

// Unlinks the groups under `parent` named with `prefix` whose increment is after keep_through
// (or unknown: a group the writer died creating), and `parent` itself when nothing is left.
void remove_groups_after(hid_t file, const std::string& parent, const std::string& prefix,
                         uint64_t keep_through) {
  if (!exists(file, parent)) return;
  Handle p = open_group(file, parent);
  for (const auto& name : link_names(file, parent)) {
    if (!name.starts_with(prefix)) continue;
    std::optional<uint64_t> k;
    {
      Handle g = open_group(p.get(), name);
      k = group_increment(g.get());
    }
    if (!k || *k > keep_through) delete_link(p.get(), name);
  }
  if (link_names(file, parent).empty()) delete_link(file, parent);
}

// The rows of /distribution kept: the group is the writer's from the first increment with a
// grid on, earlier rows back-filled (NaN alignment, solid fraction and bounds, zero counts). Kept
// rows that are all back-fill mean the grid came later: then the group goes, to be created again.
void trim_distribution(hid_t file, hsize_t rows) {
  if (!exists(file, "distribution")) return;
  bool real = false;
  if (rows > 0) {
    shrink(file, "distribution/alignment", rows);
    shrink(file, "distribution/count", rows);
    shrink(file, "distribution/bounds", rows);
    const bool has_sf = exists(file, "distribution/solid_fraction");
    if (has_sf) shrink(file, "distribution/solid_fraction", rows);
    const auto a = read_doubles(file, "distribution/alignment");
    const auto c = read_doubles(file, "distribution/count");
    const auto b = read_doubles(file, "distribution/bounds");
    const auto sf = has_sf ? read_doubles(file, "distribution/solid_fraction") : a;
    const auto finite = [](double v) { return std::isfinite(v); };
    real = std::any_of(a.begin(), a.end(), finite) || std::any_of(b.begin(), b.end(), finite) ||
           std::any_of(c.begin(), c.end(), [](double v) { return v != 0; }) ||
           std::any_of(sf.begin(), sf.end(), finite);
  }
  if (!real) delete_link(file, "distribution");
}

// /coupling: the leading records of increments up to keep_through (a record's increment row is
// written last, so a record cut short by a crash has none, or reads 0 there).
void trim_coupling(hid_t file, uint64_t keep_through) {
  if (!exists(file, "coupling")) return;
  hsize_t kept = 0;
  if (exists(file, "coupling/increment")) {
    double previous = 0;
    for (double k : read_doubles(file, "coupling/increment")) {
      if (!(k > previous && k <= static_cast<double>(keep_through))) break;
      previous = k;
      ++kept;
    }
  }
  if (kept == 0) {
    delete_link(file, "coupling");
    return;
  }
  hsize_t history = 0;
  if (exists(file, "coupling/history")) {
    std::vector<hsize_t> dims;
    const auto h = read_doubles(file, "coupling/history", &dims);
    for (; history < dims.at(0); ++history) {
      if (!(h[dims.at(1) * history] <= static_cast<double>(keep_through))) break;
    }
    shrink(file, "coupling/history", history);
  }
  shrink(file, "coupling/pressure", kept);
  shrink(file, "coupling/increment", kept);
}

}  // namespace

void check_results_file(hid_t file, const std::filesystem::path& h5) {
  const std::string what = h5.string() + " is not a mushy results file";
  if (!has_attribute(file, "format") || read_string_attribute(file, "format") != "mushy-results") {
    throw std::runtime_error(what + " (no root attribute format = \"mushy-results\")");
  }
  if (!has_attribute(file, "layout_version") ||
      read_uint64_attribute(file, "layout_version") != kLayoutVersion) {
    throw std::runtime_error(h5.string() + ": layout_version is not " +
                             std::to_string(kLayoutVersion) +
                             ", the only one this mushy reads for resuming");
  }
  if (!exists(file, "metrics/increment") || dataset_dims(file, "metrics/increment").at(0) == 0) {
    throw std::runtime_error(h5.string() +
                             " has no setup (no row in /metrics/increment): the run died before "
                             "its packing was stored; start it again instead of resuming");
  }
  if (complete_increments(file).empty()) {
    throw std::runtime_error(h5.string() +
                             " has no complete setup row (/metrics/increment[0] is not 0): the "
                             "run died while storing its packing; start it again instead");
  }
}

std::vector<uint64_t> complete_increments(hid_t file) {
  std::vector<uint64_t> out;
  const auto inc = read_doubles(file, "metrics/increment");
  for (size_t i = 0; i < inc.size(); ++i) {
    const double k = inc[i];
    if (!std::isfinite(k) || k < 0 || (i == 0 && k != 0) ||
        (i > 0 && k <= static_cast<double>(out.back()))) {
      break;
    }
    out.push_back(static_cast<uint64_t>(k));
  }
  // A frame or mesh cut short: its increment and the later ones are not complete.
  auto cut = [&out](uint64_t k) {
    while (out.size() > 1 && out.back() >= k) out.pop_back();
  };
  for (const auto& [parent, prefix, complete] :
       {std::tuple{"frames", "frame_", &frame_complete}, {"fem", "mesh_", &mesh_complete}}) {
    if (!exists(file, parent)) continue;
    Handle p = open_group(file, parent);
    for (const auto& name : link_names(file, parent)) {
      if (!name.starts_with(prefix)) continue;
      Handle g = open_group(p.get(), name);
      const auto k = group_increment(g.get());
      if (k && !complete(g.get())) cut(*k);
    }
  }
  return out;
}

RunInfo read_run_info(hid_t file) {
  RunInfo info;
  auto text = [file](const char* name) {
    return has_attribute(file, name) ? read_string_attribute(file, name) : std::string();
  };
  info.run_name = text("run_name");
  info.mode = text("mode");
  info.fem_backend = text("fem_backend");
  info.dem_backend = text("dem_backend");
  info.software_version = text("software_version");
  info.seed = has_attribute(file, "seed") ? read_uint64_attribute(file, "seed") : 0;
  info.case_text = read_string(file, "case");
  info.resolved_case = read_string(file, "case_resolved");
  info.overrides = read_strings(file, "overrides");
  return info;
}

void remove_after(hid_t file, uint64_t keep_through, uint64_t kept_rows) {
  for (const auto& name : link_names(file, "metrics")) shrink(file, "metrics/" + name, kept_rows);
  if (exists(file, "interface/coords")) shrink(file, "interface/coords", kept_rows);
  // /distribution and /crop have a row per increment after the setup.
  const hsize_t increment_rows = kept_rows - 1;
  trim_distribution(file, increment_rows);
  if (exists(file, "crop")) {
    if (increment_rows == 0) {
      delete_link(file, "crop");  // created by the first append_increment
    } else {
      shrink(file, "crop/rectangle", increment_rows);
    }
  }
  remove_groups_after(file, "frames", "frame_", keep_through);
  remove_groups_after(file, "fem", "mesh_", keep_through);
  trim_coupling(file, keep_through);
  write_attribute(file, "increments", uint64_t{increment_rows});
}

}  // namespace mushy::results::internal
