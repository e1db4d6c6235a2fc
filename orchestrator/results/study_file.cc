#include "orchestrator/results/study_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "orchestrator/results/impl/h5.h"

namespace mushy::results {
namespace {

using internal::Handle;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The observables of `items` (runs or levels) stacked: name/curve [n, m], name/end [n, e]
// (padded with NaN), and the scalars spread/error as [n] each.
template <class Item>
void write_observables(hid_t group, const std::vector<Item>& items, std::size_t points,
                       bool with_spread) {
  std::vector<std::string> names;
  for (const auto& it : items)
    for (const auto& o : it.observables)
      if (std::find(names.begin(), names.end(), o.name) == names.end()) names.push_back(o.name);
  const Handle obs = internal::create_group(group, "observables");
  for (const auto& name : names) {
    const Handle g = internal::create_group(obs.get(), name);
    std::size_t end_len = 0;
    std::string unit;
    for (const auto& it : items)
      for (const auto& o : it.observables)
        if (o.name == name) {
          end_len = std::max(end_len, o.end_mean.size());
          unit = o.unit;
        }
    internal::write_attribute(g.get(), "unit", unit);
    const std::size_t n = items.size();
    std::vector<double> curve(n * points, kNaN), end(n * end_len, kNaN), ce(n, kNaN), ee(n, kNaN),
        cs(n, kNaN), es(n, kNaN);
    for (std::size_t i = 0; i < n; ++i)
      for (const auto& o : items[i].observables)
        if (o.name == name) {
          for (std::size_t k = 0; k < std::min(points, o.curve_mean.size()); ++k)
            curve[i * points + k] = o.curve_mean[k];
          for (std::size_t k = 0; k < o.end_mean.size(); ++k) end[i * end_len + k] = o.end_mean[k];
          ce[i] = o.curve_error;
          ee[i] = o.end_error;
          cs[i] = o.curve_spread;
          es[i] = o.end_spread;
        }
    const hsize_t hn = n;
    bool has_curve = false;  // the grids have an end only
    for (const auto& it : items)
      for (const auto& o : it.observables)
        if (o.name == name && !o.curve_mean.empty()) has_curve = true;
    if (has_curve && points > 0)
      internal::write_doubles(g.get(), "curve", {hn, points}, curve.data());
    internal::write_doubles(g.get(), "end", {hn, end_len}, end.data());
    if (has_curve) internal::write_doubles(g.get(), "curve_error", {hn}, ce.data());
    internal::write_doubles(g.get(), "end_error", {hn}, ee.data());
    if (with_spread) {
      if (has_curve) internal::write_doubles(g.get(), "curve_spread", {hn}, cs.data());
      internal::write_doubles(g.get(), "end_spread", {hn}, es.data());
    }
  }
}

std::string number(double v, const char* fmt = "%.4g") {
  if (std::isnan(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

const ObservableStats* find(const std::vector<ObservableStats>& v, const std::string& name) {
  for (const auto& o : v)
    if (o.name == name) return &o;
  return nullptr;
}

}  // namespace

void write_study_h5(const StudyData& d, const std::filesystem::path& h5) {
  internal::write_file_atomically(h5, [&](hid_t f) {
    internal::write_attribute(f, "format", std::string("mushy-study"));
    internal::write_attribute(f, "layout_version", uint32_t{1});
    internal::write_attribute(f, "case_name", d.case_name);
    internal::write_attribute(f, "case_file", d.case_file);
    internal::write_strings(f, "sets", d.sets);
    const hsize_t points = d.reductions.size();
    internal::write_doubles(f, "reductions", {points}, d.reductions.data());

    const Handle runs = internal::create_group(f, "runs");
    std::vector<std::string> knob, level, folder, status;
    std::vector<double> seed, cpu, wall, steps, resumed, level_index;
    for (const auto& r : d.runs) {
      knob.push_back(r.knob);
      level.push_back(r.level);
      folder.push_back(r.folder);
      status.push_back(r.status);
      seed.push_back(static_cast<double>(r.seed));
      cpu.push_back(r.cpu_time);
      wall.push_back(r.wall_time);
      steps.push_back(r.dem_steps);
      resumed.push_back(r.resumed ? 1 : 0);
      level_index.push_back(static_cast<double>(r.level_index));
    }
    const hsize_t n = d.runs.size();
    internal::write_strings(runs.get(), "knob", knob);
    internal::write_strings(runs.get(), "level", level);
    internal::write_strings(runs.get(), "folder", folder);
    internal::write_strings(runs.get(), "status", status);
    internal::write_doubles(runs.get(), "seed", {n}, seed.data());
    internal::write_doubles(runs.get(), "level_index", {n}, level_index.data());
    internal::write_doubles(runs.get(), "cpu_time", {n}, cpu.data());
    internal::write_doubles(runs.get(), "wall_time", {n}, wall.data());
    internal::write_doubles(runs.get(), "dem_steps", {n}, steps.data());
    internal::write_doubles(runs.get(), "resumed", {n}, resumed.data());
    write_observables(runs.get(), d.runs, points, false);

    const Handle levels = internal::create_group(f, "levels");
    std::vector<std::string> lk, ll;
    std::vector<double> value, ref, completed, lcpu, lwall, lsteps;
    for (const auto& l : d.levels) {
      lk.push_back(l.knob);
      ll.push_back(l.level);
      value.push_back(l.value);
      ref.push_back(l.reference ? 1 : 0);
      completed.push_back(static_cast<double>(l.completed));
      lcpu.push_back(l.cpu_time);
      lwall.push_back(l.wall_time);
      lsteps.push_back(l.dem_steps);
    }
    const hsize_t m = d.levels.size();
    internal::write_strings(levels.get(), "knob", lk);
    internal::write_strings(levels.get(), "level", ll);
    internal::write_doubles(levels.get(), "value", {m}, value.data());
    internal::write_doubles(levels.get(), "reference", {m}, ref.data());
    internal::write_doubles(levels.get(), "completed", {m}, completed.data());
    internal::write_doubles(levels.get(), "cpu_time", {m}, lcpu.data());
    internal::write_doubles(levels.get(), "wall_time", {m}, lwall.data());
    internal::write_doubles(levels.get(), "dem_steps", {m}, lsteps.data());
    write_observables(levels.get(), d.levels, points, true);

    const Handle knobs = internal::create_group(f, "knobs");
    for (const auto& k : d.knobs) {
      const Handle g = internal::create_group(knobs.get(), k.key);
      internal::write_attribute(g.get(), "reference", k.reference);
      internal::write_attribute(g.get(), "observed_order", k.observed_order);
      std::vector<double> idx;
      for (auto i : k.levels) idx.push_back(static_cast<double>(i));
      internal::write_doubles(g.get(), "levels", {idx.size()}, idx.data());
      struct One {
        std::vector<ObservableStats> observables;
      };
      write_observables(g.get(), std::vector<One>{{k.reference_values}}, points, false);
    }
  });
}

void write_study_text(const StudyData& d, const std::filesystem::path& txt) {
  std::ofstream out(txt);
  out << "mushy study of " << d.case_name << " (" << d.case_file << ")";
  for (const auto& s : d.sets) out << " --set " << s;
  out << "\n\nError = largest |mean over seeds - reference| over the A-reduction curve (every 5 %) "
         "and at the end; spread = standard deviation over the seeds (an error below it is "
         "noise, not bias).\n";
  for (const auto& k : d.knobs) {
    out << "\n" << k.key << ": reference " << k.reference << "\n";
    char head[256];
    std::snprintf(head, sizeof head, "  %-12s %5s %9s %9s %11s %9s %9s %9s %9s %11s %11s\n",
                  "level", "runs", "CPU s", "wall s", "DEM steps", "A end", "A err", "A curve",
                  "A spread", "p_if err", "p_if spread");
    out << head;
    for (std::size_t li : k.levels) {
      const auto& l = d.levels[li];
      const auto* a = find(l.observables, "alignment");
      const auto* p = find(l.observables, "mean_interface_pressure");
      char row[512];
      std::snprintf(
          row, sizeof row, "  %-12s %2zu/%-2zu %9s %9s %11s %9s %9s %9s %9s %11s %11s%s\n",
          l.level.c_str(), l.completed, l.runs, number(l.cpu_time, "%.1f").c_str(),
          number(l.wall_time, "%.1f").c_str(), number(l.dem_steps, "%.0f").c_str(),
          number(a && !a->end_mean.empty() ? a->end_mean[0] : kNaN).c_str(),
          number(a ? a->end_error : kNaN, "%.2e").c_str(),
          number(a ? a->curve_error : kNaN, "%.2e").c_str(),
          number(a ? a->end_spread : kNaN, "%.2e").c_str(),
          number(p ? p->end_error : kNaN, "%.2e").c_str(),
          number(p ? p->end_spread : kNaN, "%.2e").c_str(), l.reference ? "  (reference)" : "");
      out << row;
    }
  }
  std::size_t failed = 0;
  for (const auto& r : d.runs)
    if (r.status != "completed") ++failed;
  if (failed > 0) {
    out << "\n" << failed << " run(s) did not complete:\n";
    for (const auto& r : d.runs)
      if (r.status != "completed") out << "  " << r.folder << ": " << r.status << "\n";
  }
  out << "\nstudy.h5 holds every observable of every run and level (crop loss, cropped A, magnet "
         "pressure, die load, the grids of A and solid fraction, liquid volume and pressure).\n";
  if (!out) throw std::runtime_error("cannot write " + txt.string());
}

}  // namespace mushy::results
