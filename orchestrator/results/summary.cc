#include "orchestrator/results/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/quasi_static.h"

namespace mushy::results {
namespace {

// Appends one line to the summary.
using Line = std::function<void(const std::string&)>;

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// "-" for NaN, else printf with the given format.
std::string value(const char* fmt, double v, int width) {
  const std::string s = std::isfinite(v) ? format(fmt, v) : "-";
  return format("%*s", width, s.c_str());
}

// y at x = t by linear interpolation in the first segment of xs that brackets t.
double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double t) {
  const size_t n = std::min(xs.size(), ys.size());
  for (size_t i = 0; i < n; ++i) {
    if (xs[i] == t) return ys[i];
    if (i + 1 < n && xs[i] < t && t < xs[i + 1]) {
      const double f = (t - xs[i]) / (xs[i + 1] - xs[i]);
      return (1 - f) * ys[i] + f * ys[i + 1];
    }
  }
  return std::nan("");
}

// The index of the largest (or, with `least`, the smallest) finite value; none if no value is.
std::optional<size_t> extreme(const std::vector<double>& v, bool least) {
  std::optional<size_t> best;
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) continue;
    if (!best || (least ? v[i] < v[*best] : v[i] > v[*best])) best = i;
  }
  return best;
}

// The index of the last finite value; none if no value is.
std::optional<size_t> last_finite(const std::vector<double>& v) {
  for (size_t i = v.size(); i-- > 0;) {
    if (std::isfinite(v[i])) return i;
  }
  return std::nullopt;
}

double nansum(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) {
    if (std::isfinite(x)) s += x;
  }
  return s;
}

// The two-way coupling of the increments with a CouplingRecord (none: no block).
void coupling_section(const internal::ResultsFile& f, const Line& line) {
  const auto iterations = f.metric("coupling_iterations");
  const auto increment = f.metric("increment");
  const auto converged = f.metric("coupling_converged");
  const auto residual = f.metric("coupling_pressure_residual");
  const auto change = f.metric("coupling_displacement_change");
  std::vector<size_t> coupled, failed;
  double total = 0;
  for (size_t i = 0; i < iterations.size(); ++i) {
    if (!std::isfinite(iterations[i])) continue;
    coupled.push_back(i);
    total += iterations[i];
    if (i < converged.size() && converged[i] == 0) failed.push_back(i);
  }
  if (coupled.empty()) return;
  auto inc = [&increment](size_t i) { return format("%.0f", increment.at(i)); };
  line(
      format("Coupling (%s: %zu coupled increments)", f.attribute("mode").c_str(), coupled.size()));
  const size_t i_max = *extreme(iterations, false);
  line(format(
      "  iterations               %.0f in all, %.2f per increment on average, at most "
      "%.0f at increment %s",
      total, total / static_cast<double>(coupled.size()), iterations[i_max], inc(i_max).c_str()));
  std::string list;
  constexpr size_t kListed = 5;
  for (size_t j = 0; j < std::min(failed.size(), kListed); ++j) {
    list += (j ? ", " : ": ") + inc(failed[j]);
  }
  if (failed.size() > kListed) list += format(", ... (%zu more)", failed.size() - kListed);
  line(format("  not converged            %zu", failed.size()) +
       (failed.empty() ? std::string() : " increments" + list));
  auto largest = [&](const char* what, const std::vector<double>& v) {
    const auto i = extreme(v, false);
    line(format("  %-25s", what) +
         (i ? format("%.3g at increment %s", v[*i], inc(*i).c_str()) : std::string("-")));
  };
  largest("max pressure residual", residual);  // final, per increment
  largest("max displacement change", change);
  line("");
}

// What the stored frames (and meshes) cost in results.h5: the animation's price
// (output.frames_at).
void storage_lines(const internal::ResultsFile& f, const Line& line) {
  auto mb = [](double bytes) { return format("%.3g MB", bytes / 1e6); };
  const auto frames = f.frame_names();
  if (!frames.empty()) {
    std::vector<double> steps;  // the median spacing in reduction
    for (size_t i = 1; i < frames.size(); ++i)
      steps.push_back(f.number_attribute("/frames/" + frames[i], "reduction") -
                      f.number_attribute("/frames/" + frames[i - 1], "reduction"));
    std::sort(steps.begin(), steps.end());
    const double bytes = static_cast<double>(f.storage_bytes("/frames"));
    line(format("frames           %zu stored", frames.size()) +
         (steps.empty() ? std::string()
                        : format(", every %.3g %% of reduction", 100.0 * steps[steps.size() / 2])) +
         ": " + mb(bytes) +
         format(", %.3g kB each (output.frames_at)", bytes / 1e3 / frames.size()));
  }
  const auto meshes = f.mesh_names();
  if (!meshes.empty()) {
    const double bytes = static_cast<double>(f.storage_bytes("/fem"));
    line(format("FEM meshes       %zu stored: ", meshes.size()) + mb(bytes) +
         format(", %.3g kB each", bytes / 1e3 / meshes.size()));
  }
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(f.path(), ec);
  if (!ec) line("results.h5       " + mb(static_cast<double>(file_bytes)));
}

// The reduction of every row of a table every `every` up to the final reduction: (printed,
// looked up), the last snapped to the final value so it is not lost to rounding.
std::vector<std::pair<double, double>> table_steps(double every, double final_reduction) {
  std::vector<std::pair<double, double>> steps;
  for (int k = 0;; ++k) {
    const double t = k * every;
    if (t > final_reduction + 1e-9) break;
    steps.emplace_back(t, std::abs(t - final_reduction) < 1e-9 ? final_reduction : t);
  }
  return steps;
}

// The run: its identity, status, grains, increments and what its storage costs.
void run_section(const internal::ResultsFile& f, const Line& line) {
  const std::string title = "mushy results: " + f.attribute("run_name");
  line(title);
  line(std::string(title.size(), '='));
  line("mode             " + f.attribute("mode"));
  line("backends         FEM " + f.attribute("fem_backend") + ", DEM " +
       f.attribute("dem_backend"));
  line("seed             " + f.attribute("seed"));
  line("version          " + f.attribute("software_version"));
  line("created          " + f.attribute("created"));
  line("status           " + f.attribute("status"));
  std::string shape;
  if (f.dimension() == 3) {  // what the grains are, from the packed state when it is stored
    shape = " (axisymmetric";
    const auto names = f.frame_names();
    if (!names.empty()) {
      const auto first = f.frame(names.front());
      shape += format(", %zu %s", first.count, first.all_discs() ? "spheres" : "spheroids");
    }
    shape += ")";
  }
  line("grains           " + value("%.0f", f.number_attribute("/setup", "grain_count"), 0) + shape);
  line("increments       " + std::to_string(f.rows() > 0 ? f.rows() - 1 : 0));
  storage_lines(f, line);
  line("");
}

// The packed state (/setup/packing).
void packing_section(const internal::ResultsFile& f, const Line& line) {
  const std::string pk = "/setup/packing";
  auto pa = [&](const char* name) { return f.number_attribute(pk, name); };
  line("Packing (0 % reduction)");
  line("  converged             " + std::string(pa("converged") > 0 ? "yes" : "NO"));
  line("  relaxation steps      " + value("%.0f", pa("steps"), 0));
  line("  wall time             " + value("%.3g s", pa("wall_time"), 0));
  line("  solid fraction        " + value("%.4f", pa("solid_fraction"), 0));
  // Random orientation: 2/π in plane strain [4.26], π/4 for spheroids in 3D [4.27].
  line("  alignment A [2.8]     " + value("%.4f", pa("alignment"), 0) +
       (f.dimension() == 3
            ? format("   (random orientation in 3D: pi/4 = %.4f)", std::numbers::pi / 4)
            : format("   (random orientation: 2/pi = %.4f)", 2.0 / std::numbers::pi)));
  line("  max / mean overlap    " + value("%.4g", pa("max_overlap"), 0) + " / " +
       value("%.4g", pa("mean_overlap"), 0) + " of the minor semi-axis");
  line("  residual force        " + value("%.3g", pa("residual_force"), 0) + " (max |F| / K_n r)");
  line("  minor semi-axis       " + value("%.4g mm", 1e3 * pa("grain_minor_semi_axis"), 0));
  line("  time step             " + value("%.3g s", pa("time_step"), 0) + " (critical " +
       value("%.3g s", pa("critical_time_step"), 0) + ")");
  line("");
}

// A, A cropped, C and the mean interface pressure every `every` of reduction.
void alignment_section(const internal::ResultsFile& f, const Line& line, double every) {
  const bool three_d = f.dimension() == 3;
  const auto r = f.metric("reduction");
  const double final_reduction = r.empty() ? 0.0 : r.back();
  const auto a = f.metric("alignment");
  const auto ac = f.metric("alignment_cropped");
  const auto c = f.metric("crop_loss");
  const auto p = f.metric("mean_interface_pressure");
  const auto m = f.metric("magnet_reduction");
  line(format("Alignment every %g %% of reduction (linear between increments; final %.2f %%)",
              100.0 * every, 100.0 * final_reduction));
  line("  (reduction: the workpiece's, die stroke / its initial height; magnet: the magnet's own)");
  // The crop loss C [3.1] is a plane-strain measure (NaN in 3D): no column for it there.
  line(three_d ? "  reduction %         A   A cropped   p interface (MPa)   magnet %"
               : "  reduction %         A   A cropped    C [3.1]   p interface (MPa)   magnet %");
  for (const auto& [t, at] : table_steps(every, final_reduction)) {
    line(format("  %11.1f", 100.0 * t) + value("%.4f", interpolate(r, a, at), 10) +
         value("%.4f", interpolate(r, ac, at), 12) +
         (three_d ? std::string() : value("%.4f", interpolate(r, c, at), 11)) +
         value("%.4f", 1e-6 * interpolate(r, p, at), 20) +
         value("%.1f", 100.0 * interpolate(r, m, at), 11));
  }
  if (three_d) line("  (axisymmetric: the crop loss C [3.1] is not defined in 3D)");
  line("");
}

// The quasi-static watch: the inertial number and the kinetic / elastic energy ratio at the end
// and at their largest over the increments (row 0, the packing, has neither), and whether the
// run stayed below the quasi-static bound (quasi_static.h).
void quasi_static_section(const internal::ResultsFile& f, const Line& line) {
  const auto increment = f.metric("increment");
  auto series = [&](const char* what, const std::vector<double>& v) {
    const bool any = v.size() > 1;
    const auto i = extreme(v, false);
    line(format("  %-26s", what) + (any ? value("%.3g", v.back(), 0) : std::string("-")) +
         " at the end, largest " +
         (i ? format("%.3g at increment %.0f", v[*i], increment.at(*i)) : std::string("-")));
    return i;
  };
  line("Quasi-static watch (I = strain rate x grain size x sqrt(scaled density / pressure))");
  const auto inertial = f.metric("inertial_number");
  const auto i = series("inertial number I", inertial);
  series("kinetic / elastic energy", f.metric("energy_ratio"));
  line("  " + (i ? quasi_static_verdict(inertial[*i], static_cast<std::uint32_t>(increment.at(*i)))
                 : quasi_static_verdict(std::nan(""), 0)));
  line("");
}

// What the springs cost: the overlaps over the stroke (contact.stiffness_scaling softens them).
void overlap_section(const internal::ResultsFile& f, const Line& line) {
  const auto increment = f.metric("increment");
  const auto max_overlap = f.metric("max_overlap");
  const auto mean_overlap = f.metric("mean_overlap");
  if (max_overlap.size() < 2) return;
  std::vector<double> stroke(max_overlap.begin() + 1, max_overlap.end());
  const auto i = extreme(stroke, false);
  line("Contact overlap over the stroke (fraction of the minor semi-axis)");
  line("  largest                    " +
       (i ? format("%.4g at increment %.0f", stroke[*i], increment.at(*i + 1)) : std::string("-")));
  line("  mean at the end            " + value("%.4g", mean_overlap.back(), 0));
  line("");
}

// The liquid cells every `every` of reduction, when the run has them.
void liquid_section(const internal::ResultsFile& f, const Line& line, double every) {
  const auto active = f.metric("liquid_active_cells");
  if (std::none_of(active.begin(), active.end(), [](double v) { return std::isfinite(v); })) {
    return;
  }
  const auto r = f.metric("reduction");
  const double final_reduction = r.empty() ? 0.0 : r.back();
  const auto ratio = internal::billet_volume_ratio(f);
  const auto mean = f.metric("liquid_mean_pressure");
  double p_max = 0;
  for (double v : mean) {
    if (std::isfinite(v)) p_max = std::max(p_max, std::abs(v));
  }
  // MPa unless every pressure is below 0.1 MPa (as in the snapshots).
  const bool mpa = p_max >= 1e5;
  line(
      format("Liquid cells every %g %% of reduction (linear between increments; V0 = first "
             "recorded billet volume)",
             100.0 * every));
  line(std::string("  reduction %     V / V0   active cells   p mean (") + (mpa ? "MPa" : "kPa") +
       ")");
  for (const auto& [t, at] : table_steps(every, final_reduction)) {
    line(format("  %11.1f", 100.0 * t) + value("%.4f", interpolate(r, ratio, at), 11) +
         value("%.0f", interpolate(r, active, at), 15) +
         value("%.4f", (mpa ? 1e-6 : 1e-3) * interpolate(r, mean, at), 15));
  }
  const auto rebuilds = f.metric("liquid_rebuilds");
  double last_rebuilds = std::nan("");
  for (double v : rebuilds) {
    if (std::isfinite(v)) last_rebuilds = v;
  }
  line("  triangulations rebuilt    " + value("%.0f", last_rebuilds, 0));
  line(format("  DEM time on the cells     %.3f s triangulation + %.3f s pressure",
              nansum(f.metric("dem_time_triangulation")), nansum(f.metric("dem_time_pressure"))));
  line("");
}

// The capsule FEM: whenever the run has a capsule (an interface, meshes or a die load).
void capsule_section(const internal::ResultsFile& f, const Line& line) {
  const auto load = f.metric("die_load");
  const auto meshes = f.mesh_names();
  if (!internal::exists(f.id(), "interface") && meshes.empty() && !extreme(load, false)) return;
  const auto r = f.metric("reduction");
  const auto stroke = internal::die_stroke(f);
  const auto pm = f.metric("magnet_pressure");
  const auto quality = f.metric("mesh_quality");
  const auto remeshes = f.metric("remeshes");
  auto at = [&r](size_t i) { return format(" at %.1f %% reduction", 100.0 * r.at(i)); };
  line("Capsule FEM");
  line(format("  die angle                %.2f deg (positive concave)",
              f.die_angle() * 180.0 / std::numbers::pi));
  if (const auto i = extreme(load, false)) {
    line(format("  peak die load            %.4g kN", 1e-3 * load[*i]) + at(*i) +
         (std::isfinite(stroke.at(*i)) ? format(" (die stroke %.3f mm)", 1e3 * stroke[*i])
                                       : std::string()));
  } else {
    line("  peak die load            -");
  }
  if (const auto i = last_finite(pm)) {
    line(format("  final magnet pressure    %.4g MPa", 1e-6 * pm[*i]) + at(*i));
  } else {
    line("  final magnet pressure    -");
  }
  const auto i_remesh = last_finite(remeshes);
  line("  remeshes                 " + value("%.0f", i_remesh ? remeshes[*i_remesh] : NAN, 0));
  if (const auto i = extreme(quality, true)) {
    line(format("  worst mesh quality       %.4f", quality[*i]) + at(*i));
  } else {
    line("  worst mesh quality       -");
  }
  line(format("  meshes stored            %zu", meshes.size()) +
       (meshes.empty() ? std::string() : " (/fem)"));
  line("");
}

// A grid of the final distribution, top row first.
void grid_lines(const Line& line, const internal::Distribution& d, const std::vector<double>& v,
                const char* fmt) {
  for (uint32_t row = d.ny; row-- > 0;) {
    std::string s = " ";
    for (uint32_t col = 0; col < d.nx; ++col) s += value(fmt, v[size_t{row} * d.nx + col], 7);
    line(s);
  }
}

// The final distribution of A (and grains, solid fraction) over the cells.
void distribution_section(const internal::ResultsFile& f, const Line& line) {
  const bool three_d = f.dimension() == 3;
  if (const auto d = f.final_distribution()) {
    // In 3D the grid is over rings (r, z) of the meridian half-plane.
    line(format(
        "Distribution of A at the end (%u x %u cells%s, top row first; %s %.3f..%.3f mm, "
        "%s %.3f..%.3f mm)",
        d->nx, d->ny, three_d ? ", rings of the meridian half-plane" : "", three_d ? "r" : "x",
        1e3 * d->x0, 1e3 * d->x1, three_d ? "z" : "y", 1e3 * d->y0, 1e3 * d->y1));
    // A grid wider or taller than a screen is no table to read (a 1000 x 1000 grid made a
    // 21 MB summary): the values are in results.h5.
    constexpr uint32_t kMaxColumns = 24, kMaxRows = 40;
    if (d->nx > kMaxColumns || d->ny > kMaxRows) {
      line(
          format("  (more than %u x %u cells: not printed here; the values are in results.h5, "
                 "/distribution/alignment, count%s)",
                 kMaxColumns, kMaxRows, d->solid_fraction.empty() ? "" : ", solid_fraction"));
      line("");
      return;
    }
    grid_lines(line, *d, d->alignment, "%.3f");
    line("grains per cell:");
    grid_lines(line, *d, d->count, "%.0f");
    if (!d->solid_fraction.empty()) {
      line("solid fraction per cell:");
      grid_lines(line, *d, d->solid_fraction, "%.3f");
    }
  } else {
    line("Distribution of A: none recorded");
  }
  line("");
}

// Where the wall time of the increments went.
void wall_time_section(const internal::ResultsFile& f, const Line& line) {
  const double fem = nansum(f.metric("wall_fem")), dem = nansum(f.metric("wall_dem"));
  const double transport = nansum(f.metric("wall_transport"));
  const double total = nansum(f.metric("wall_total"));
  auto share = [total](double v) {
    return total > 0 ? format("%5.1f %%", 100.0 * v / total) : std::string("    -");
  };
  line("Wall time over the increments (packing excluded)");
  line(format("  FEM          %10.3f s  ", fem) + share(fem));
  line(format("  DEM          %10.3f s  ", dem) + share(dem));
  line(format("  transport    %10.3f s  ", transport) + share(transport));
  line(format("  total        %10.3f s", total));
  line("  transport share of the total: " +
       (total > 0 ? format("%.1f %%", 100.0 * transport / total) : std::string("-")));
  // Grain-steps per second of the DEM's wall time, and per core of the threads it ran on.
  const double grains = f.number_attribute("/setup", "grain_count");
  const double steps = nansum(f.metric("dem_steps"));
  if (grains > 0 && steps > 0 && dem > 0) {
    const double threads = std::max(1.0, std::isnan(f.number_attribute("/setup", "dem_threads"))
                                             ? 1.0
                                             : f.number_attribute("/setup", "dem_threads"));
    const double rate = grains * steps / dem;
    line(format("  DEM speed    %.3g grain-steps/s on %.0f thread%s (run.threads): %.3g per core",
                rate, threads, threads == 1 ? "" : "s", rate / threads));
  }
}

}  // namespace

void write_summary(const std::filesystem::path& h5, const std::filesystem::path& txt,
                   double every) {
  if (!(every > 0 && every <= 1)) {
    throw std::invalid_argument("write_summary: every = " + std::to_string(every) +
                                " must be a reduction step in (0, 1], e.g. 0.05 for 5 %");
  }
  const internal::ResultsFile f(h5);
  std::string out;
  const Line line = [&out](const std::string& s) { out += s + "\n"; };

  run_section(f, line);
  if (f.number_attribute("/setup", "grain_count") > 0) {
    packing_section(f, line);
    alignment_section(f, line, every);
    quasi_static_section(f, line);
    overlap_section(f, line);
  } else {
    line("Grains: none (run.mode = fem-only: the capsule FEM alone)");
    line("");
  }
  liquid_section(f, line, every);
  capsule_section(f, line);
  coupling_section(f, line);
  distribution_section(f, line);
  wall_time_section(f, line);

  std::ofstream os(txt);
  os << out;
  if (!os) throw std::runtime_error("cannot write " + txt.string());
}

}  // namespace mushy::results
