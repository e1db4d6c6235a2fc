#include "orchestrator/results/run_observables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/stored_run.h"

namespace mushy::results {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Series {
  const char* name;
  const char* unit;
};
constexpr Series kSeries[] = {
    {"alignment", ""},         {"alignment_cropped", ""},
    {"crop_loss", ""},         {"mean_interface_pressure", "Pa"},
    {"magnet_pressure", "Pa"}, {"die_load", "N"},
    {"liquid_volume", "m^3"},  {"liquid_mean_pressure", "Pa"},
};

// The row of a [N, ny, nx] /distribution dataset that belongs to the last complete increment
// (row j is increment j + 1), or empty when there is none.
std::vector<double> last_grid(hid_t file, const std::string& name, std::size_t increments) {
  if (increments == 0 || !internal::exists(file, name)) return {};
  std::vector<hsize_t> dims;
  const auto all = internal::read_doubles(file, name, &dims);
  const std::size_t row = increments - 1;
  if (dims.size() != 3 || dims[0] <= row) return {};
  const std::size_t cells = dims[1] * dims[2];
  return {all.begin() + static_cast<std::ptrdiff_t>(row * cells),
          all.begin() + static_cast<std::ptrdiff_t>((row + 1) * cells)};
}

}  // namespace

std::vector<double> sample_curve(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& at) {
  std::vector<double> out(at.size(), kNaN);
  const std::size_t n = std::min(x.size(), y.size());
  if (n == 0) return out;
  constexpr double kTol = 1e-9;
  for (std::size_t k = 0; k < at.size(); ++k) {
    const double r = at[k];
    if (r < x[0] - kTol || r > x[n - 1] + kTol) continue;
    std::size_t i = 0;
    while (i + 1 < n && x[i + 1] < r) ++i;
    if (i + 1 >= n || std::abs(x[i] - r) <= kTol) {
      out[k] = y[i];
      continue;
    }
    const double span = x[i + 1] - x[i];
    const double t = span > 0 ? (r - x[i]) / span : 1.0;
    out[k] = y[i] + std::clamp(t, 0.0, 1.0) * (y[i + 1] - y[i]);
  }
  return out;
}

RunObservables read_run_observables(const std::filesystem::path& h5,
                                    const std::vector<double>& reductions) {
  const internal::Handle file = internal::open_file_readonly(h5);
  internal::check_results_file(file.get(), h5);
  RunObservables r;
  r.status = internal::read_string_attribute(file.get(), "status");
  r.seed = internal::read_uint64_attribute(file.get(), "seed");
  const auto rows = internal::complete_increments(file.get()).size();
  if (rows == 0) throw std::runtime_error(h5.string() + ": no increment is complete in it");
  r.increments = rows - 1;
  auto metric = [&](const std::string& name) {
    std::vector<double> v;
    if (internal::exists(file.get(), "metrics/" + name))
      v = internal::read_doubles(file.get(), "metrics/" + name);
    v.resize(rows, kNaN);
    return v;
  };
  const auto reduction = metric("reduction");
  r.final_reduction = reduction.back();
  const auto steps = metric("dem_steps");
  for (std::size_t i = 1; i < rows; ++i)
    if (std::isfinite(steps[i])) r.dem_steps += steps[i];
  r.peak_die_load = kNaN;
  for (const double load : metric("die_load"))
    if (std::isfinite(load))
      r.peak_die_load = std::isnan(r.peak_die_load) ? load : std::max(r.peak_die_load, load);
  for (const auto& s : kSeries) {
    const auto y = metric(s.name);
    r.observables.push_back({s.name, s.unit, sample_curve(reduction, y, reductions), {y.back()}});
  }
  // The distribution has a row per frame-or-increment; its last row is the run's end.
  r.observables.push_back(
      {"alignment_grid", "", {}, last_grid(file.get(), "distribution/alignment", r.increments)});
  r.observables.push_back({"solid_fraction_grid",
                           "",
                           {},
                           last_grid(file.get(), "distribution/solid_fraction", r.increments)});
  return r;
}

}  // namespace mushy::results
