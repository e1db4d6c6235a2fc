#include "orchestrator/results/view.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "orchestrator/results/impl/fem_plot.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/snapshot.h"
#include "orchestrator/results/view_script_text.h"
#include "orchestrator/results/xdmf.h"

namespace mushy::results {
namespace {

using internal::FrameData;
using internal::ResultsFile;

// Axis-aligned box x0, x1, y0, y1, z0, z1 (m), grown point by point.
struct Box {
  double b[6] = {INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY};
  void add(size_t axis, double lo, double hi) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return;
    b[2 * axis] = std::min(b[2 * axis], lo);
    b[2 * axis + 1] = std::max(b[2 * axis + 1], hi);
  }
  bool empty() const { return !(b[0] <= b[1]); }
};

// The extent of every grain (a spheroid of semi-axes a along its axis n, b across: half-extent
// sqrt(a² n_i² + b² (1 − n_i²)) along axis i) and of the interface, as the view places them.
void add_frame(Box& box, const FrameData& f) {
  for (size_t i = 0; i < f.count; ++i) {
    const double a = f.semi_axes[2 * i], b = f.semi_axes[2 * i + 1];
    double n[3] = {0, 0, 0};
    if (f.three_d()) {
      for (size_t k = 0; k < 3; ++k) n[k] = f.axis[3 * i + k];
    } else {
      n[0] = std::cos(f.angle[i]);
      n[1] = std::sin(f.angle[i]);
    }
    for (size_t k = 0; k < 3; ++k) {
      const double c = k < f.dimension ? f.coord(i, k) : 0.0;
      const double h = std::sqrt(a * a * n[k] * n[k] + b * b * (1 - n[k] * n[k]));
      box.add(k, c - h, c + h);
    }
  }
  for (size_t i = 0; i < f.interface_nodes(); ++i) {  // 3D: (x, z) in the plane y = 0, mirrored
    box.add(0, f.three_d() ? -std::abs(f.interface[2 * i]) : f.interface[2 * i],
            f.three_d() ? std::abs(f.interface[2 * i]) : f.interface[2 * i]);
    box.add(f.three_d() ? 2 : 1, f.interface[2 * i + 1], f.interface[2 * i + 1]);
  }
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) {
  std::ostringstream o;
  o.precision(10);
  o << (std::isfinite(v) ? v : 0.0);
  return o.str();
}

// The liquid pressure's range over every frame's active cells, in the unit the snapshots use.
internal::PressureScale liquid_range(const std::vector<FrameData>& frames) {
  internal::PressureScale all;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& fr : frames) {
    const auto s = internal::pressure_scale(fr);
    if (!s) continue;
    lo = std::min(lo, s->lo);
    hi = std::max(hi, s->hi);
  }
  if (!(lo <= hi)) return all;
  all.diverging = lo < 0 && hi > 0;
  if (all.diverging) lo = -(hi = std::max(-lo, hi));
  all.lo = lo;
  all.hi = hi;
  if (std::max(std::abs(lo), std::abs(hi)) < 1e5) {
    all.unit = 1e3;
    all.unit_name = "kPa";
  }
  return all;
}

std::string title(const ResultsFile& f, const FrameData& last) {
  const bool three_d = last.three_d();
  std::string shape =
      last.all_discs() ? (three_d ? "spheres" : "discs") : (three_d ? "spheroids" : "ellipses");
  std::string t = f.attribute("run_name") + ": " + std::to_string(last.count) + " " + shape;
  t += three_d ? ", 3D (the grains behind the plane y = 0)" : ", plane strain";
  return t;
}

}  // namespace

std::string view_script(const std::filesystem::path& dir) {
  const auto h5 = dir / "results.h5";
  const ResultsFile f(h5);
  std::vector<FrameData> frames;
  for (const auto& name : f.frame_names()) frames.push_back(f.frame(name));
  Box box;
  bool round = true;
  double b_max = 0;
  for (const auto& fr : frames) {
    add_frame(box, fr);
    round = round && fr.all_discs();
    for (size_t i = 0; i < fr.count; ++i) b_max = std::max(b_max, fr.semi_axes[2 * i + 1]);
  }
  const auto meshes = f.mesh_names();
  for (const auto& name : meshes) {
    const auto m = f.mesh(name);
    for (size_t i = 0; i < m.nodes(); ++i) {  // mirrored; in 3D (r, z) -> (r, 0, z)
      box.add(0, -m.coords[2 * i], m.coords[2 * i]);
      box.add(frames.empty() || !frames.back().three_d() ? 1 : 2, m.coords[2 * i + 1],
              m.coords[2 * i + 1]);
    }
  }
  if (box.empty()) throw std::runtime_error(h5.string() + " has no frame and no mesh to view");
  const uint32_t dimension = f.dimension();
  if (dimension == 2) box.add(2, -b_max, b_max);
  const auto pressure = liquid_range(frames);

  std::ostringstream run;
  run << "RUN = {\n"
      << "    \"name\": " << json_string(f.attribute("run_name")) << ",\n"
      << "    \"dir\": " << json_string(std::filesystem::absolute(dir).lexically_normal().string())
      << ",\n"
      << "    \"title\": "
      << json_string(frames.empty() ? f.attribute("run_name") + ": the capsule FEM alone"
                                    : title(f, frames.back()))
      << ",\n"
      << "    \"dimension\": " << dimension << ",\n    \"xdmf\": {";
  for (const auto& part : xdmf_parts()) {
    const auto path = xdmf_part_path(dir / "results.xdmf", part);
    run << json_string(part) << ": "
        << (std::filesystem::exists(path) ? json_string(path.filename().string()) : "None")
        << (part == xdmf_parts().back() ? "" : ", ");
  }
  run << "},\n"
      << "    \"round_grains\": " << (round ? "True" : "False") << ",\n"
      << "    \"b_max_mm\": " << number(1e3 * b_max) << ",\n"
      << "    \"strain_max\": " << number(internal::strain_scale(f).hi) << ",\n"
      << "    \"pressure_unit\": " << json_string(pressure.unit_name) << ",\n"
      << "    \"pressure_factor\": " << number(pressure.unit) << ",\n"
      << "    \"pressure_range\": [" << number(pressure.lo / pressure.unit) << ", "
      << number(pressure.hi / pressure.unit) << "],\n"
      << "    \"bounds_mm\": [";
  for (int k = 0; k < 6; ++k) run << number(1e3 * box.b[k]) << (k < 5 ? ", " : "");
  run << "],\n}\n";
  return "# ParaView view of the mushy run " + f.attribute("run_name") +
         ", written by `mushy view`.\n"
         "# Open it:  paraview --script=view.py   (or File > Load State..., Python state)\n" +
         run.str() + kViewScriptText;
}

std::filesystem::path write_view(const std::filesystem::path& dir) {
  write_xdmf(dir / "results.h5", dir / "results.xdmf");
  const auto path = dir / "view.py";
  std::ofstream os(path);
  os << view_script(dir);
  if (!os) throw std::runtime_error("cannot write " + path.string());
  return path;
}

}  // namespace mushy::results
