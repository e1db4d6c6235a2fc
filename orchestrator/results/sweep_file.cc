#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/sweep_data.h"

namespace mushy::results {
namespace {

using internal::Handle;

template <class T, class F>
std::vector<double> column(const std::vector<T>& rows, F get) {
  std::vector<double> v;
  for (const auto& r : rows) v.push_back(static_cast<double>(get(r)));
  return v;
}

void doubles(hid_t g, const std::string& name, const std::vector<double>& v) {
  internal::write_doubles(g, name, {v.size()}, v.data());
}

std::string num(double v, const char* fmt) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

}  // namespace

void write_sweep_h5(const SweepData& d, const std::string& path) {
  internal::write_file_atomically(path, [&](hid_t f) {
    internal::write_attribute(f, "format", std::string("mushy-sweep"));
    internal::write_attribute(f, "layout_version", uint32_t{1});
    internal::write_attribute(f, "sweep_file", d.sweep_file);
    internal::write_attribute(f, "case_file", d.case_file);
    internal::write_attribute(f, "strategy", d.strategy);
    internal::write_attribute(f, "min_cropped_alignment",
                              d.min_cropped_alignment.value_or(std::nan("")));
    internal::write_attribute(f, "best", d.best ? static_cast<double>(*d.best) : std::nan(""));
    internal::write_attribute(f, "best_meets_bound", d.best_meets_bound);
    internal::write_strings(f, "sets", d.sets);
    internal::write_strings(f, "factors", d.factors);

    const Handle c = internal::create_group(f, "conditions");
    const auto& cs = d.conditions;
    for (std::size_t k = 0; k < d.factors.size(); ++k) {
      std::vector<std::string> levels;
      for (const auto& r : cs) levels.push_back(k < r.levels.size() ? r.levels[k] : "");
      internal::write_strings(c.get(), "level_" + std::to_string(k), levels);
    }
    doubles(c.get(), "stage", column(cs, [](auto& r) { return r.stage; }));
    doubles(c.get(), "runs", column(cs, [](auto& r) { return r.runs; }));
    doubles(c.get(), "completed", column(cs, [](auto& r) { return r.completed; }));
    doubles(c.get(), "crop_loss", column(cs, [](auto& r) { return r.crop_loss; }));
    doubles(c.get(), "crop_loss_spread", column(cs, [](auto& r) { return r.crop_loss_spread; }));
    doubles(c.get(), "cropped_alignment", column(cs, [](auto& r) { return r.cropped_alignment; }));
    doubles(c.get(), "cropped_alignment_spread",
            column(cs, [](auto& r) { return r.cropped_alignment_spread; }));
    doubles(c.get(), "alignment", column(cs, [](auto& r) { return r.alignment; }));
    doubles(c.get(), "alignment_spread", column(cs, [](auto& r) { return r.alignment_spread; }));
    doubles(c.get(), "peak_die_load", column(cs, [](auto& r) { return r.peak_die_load; }));
    doubles(c.get(), "peak_die_load_spread",
            column(cs, [](auto& r) { return r.peak_die_load_spread; }));
    doubles(c.get(), "pareto", column(cs, [](auto& r) { return r.pareto ? 1 : 0; }));

    const Handle r = internal::create_group(f, "runs");
    const auto& rs = d.runs;
    std::vector<std::string> folder, status;
    for (const auto& x : rs) {
      folder.push_back(x.folder);
      status.push_back(x.status);
    }
    internal::write_strings(r.get(), "folder", folder);
    internal::write_strings(r.get(), "status", status);
    doubles(r.get(), "condition", column(rs, [](auto& x) { return x.condition; }));
    doubles(r.get(), "seed", column(rs, [](auto& x) { return x.seed; }));
    doubles(r.get(), "cpu_time", column(rs, [](auto& x) { return x.cpu_time; }));
    doubles(r.get(), "wall_time", column(rs, [](auto& x) { return x.wall_time; }));
    doubles(r.get(), "crop_loss", column(rs, [](auto& x) { return x.crop_loss; }));
    doubles(r.get(), "cropped_alignment", column(rs, [](auto& x) { return x.cropped_alignment; }));
    doubles(r.get(), "alignment", column(rs, [](auto& x) { return x.alignment; }));
    doubles(r.get(), "peak_die_load", column(rs, [](auto& x) { return x.peak_die_load; }));

    if (const auto& o = d.optimum) {
      const Handle g = internal::create_group(f, "optimum");
      doubles(g.get(), "values", o->values);
      doubles(g.get(), "spreads", o->spreads);
      internal::write_strings(g.get(), "units", o->units);
      internal::write_attribute(g.get(), "crop_loss", o->crop_loss);
      internal::write_attribute(g.get(), "crop_loss_se", o->crop_loss_se);
      internal::write_attribute(g.get(), "cropped_alignment", o->cropped_alignment);
      internal::write_attribute(g.get(), "cropped_alignment_se", o->cropped_alignment_se);
      internal::write_attribute(g.get(), "meets_bound", o->meets_bound);
      internal::write_attribute(g.get(), "crop_loss_residual_std", o->crop_loss_residual_std);
      internal::write_attribute(g.get(), "crop_loss_pure_error_std", o->crop_loss_pure_error_std);
      internal::write_attribute(g.get(), "cropped_alignment_residual_std",
                                o->cropped_alignment_residual_std);
      internal::write_attribute(g.get(), "cropped_alignment_pure_error_std",
                                o->cropped_alignment_pure_error_std);
      internal::write_attribute(g.get(), "points", static_cast<double>(o->points));
      internal::write_attribute(g.get(), "observations", static_cast<double>(o->observations));
      internal::write_attribute(
          g.get(), "confirmation",
          o->confirmation ? static_cast<double>(*o->confirmation) : std::nan(""));
      // Per factor: value, C, its se, cropped A, its se along the factor through the optimum.
      for (std::size_t k = 0; k < o->profiles.size(); ++k) {
        const auto& p = o->profiles[k];
        std::vector<double> rows;
        for (std::size_t i = 0; i < p.value.size(); ++i)
          for (double v : {p.value[i], p.crop_loss[i], p.crop_loss_se[i], p.cropped_alignment[i],
                           p.cropped_alignment_se[i]})
            rows.push_back(v);
        internal::write_doubles(g.get(), "profile_" + std::to_string(k), {p.value.size(), 5},
                                rows.data());
      }
    }
  });
}

void write_sweep_text(const SweepData& d, const std::string& path) {
  std::ofstream out(path);
  out << "mushy sweep " << d.sweep_file << " (case " << d.case_file << ", strategy " << d.strategy
      << ")\n";
  for (const auto& s : d.sets) out << "  --set " << s << "\n";
  out << "objective: least crop loss C [3.1]";
  if (d.min_cropped_alignment)
    out << " with cropped A [3.3] >= " << num(*d.min_cropped_alignment, "%.4g");
  out << "; mean +- standard deviation over the seeds\n\n";
  char head[512];
  std::string factor_head;
  for (const auto& f : d.factors) {
    char b[64];
    std::snprintf(b, sizeof b, "%-28s ", f.c_str());
    factor_head += b;
  }
  std::snprintf(head, sizeof head, "%s%5s %5s %19s %19s %19s %14s\n", factor_head.c_str(), "stage",
                "runs", "C", "cropped A", "A", "peak load kN");
  out << head;
  for (std::size_t i = 0; i < d.conditions.size(); ++i) {
    const auto& c = d.conditions[i];
    std::string levels;
    for (std::size_t k = 0; k < d.factors.size(); ++k) {
      char b[64];
      const std::string l = k < c.levels.size() && !c.levels[k].empty() ? c.levels[k] : "(case)";
      std::snprintf(b, sizeof b, "%-28s ", l.c_str());
      levels += b;
    }
    char row[512];
    std::snprintf(
        row, sizeof row, "%s%5zu %2zu/%-2zu %9s +- %-6s %9s +- %-6s %9s +- %-6s %14s%s%s\n",
        levels.c_str(), c.stage + 1, c.completed, c.runs, num(c.crop_loss, "%.4f").c_str(),
        num(c.crop_loss_spread, "%.4f").c_str(), num(c.cropped_alignment, "%.4f").c_str(),
        num(c.cropped_alignment_spread, "%.4f").c_str(), num(c.alignment, "%.4f").c_str(),
        num(c.alignment_spread, "%.4f").c_str(), num(1e-3 * c.peak_die_load, "%.4g").c_str(),
        c.pareto ? "  pareto" : "", d.best && *d.best == i ? "  <- chosen" : "");
    out << row;
  }
  out << "\n";
  if (!d.best)
    out << "chosen: none (no condition completed)\n";
  else if (!d.best_meets_bound)
    out << "chosen: condition " << *d.best + 1
        << ": no condition reaches the cropped-A bound; this one comes closest\n";
  if (const auto& o = d.optimum) {
    out << "optimum of the response surfaces (" << o->points << " conditions, " << o->observations
        << " runs):";
    for (std::size_t k = 0; k < o->values.size() && k < d.factors.size(); ++k)
      out << (k ? "," : "") << " " << d.factors[k] << " = " << num(o->values[k], "%.4g") << " +- "
          << num(o->spreads[k], "%.2g") << (o->units[k].empty() ? "" : " ") << o->units[k];
    out << "\n  predicted C = " << num(o->crop_loss, "%.4f") << " +- "
        << num(o->crop_loss_se, "%.4f") << ", cropped A = " << num(o->cropped_alignment, "%.4f")
        << " +- " << num(o->cropped_alignment_se, "%.4f")
        << " (standard errors of the fits; the location's spread over draws of their "
           "coefficients)\n";
    if (!o->meets_bound) out << "  no point of the range reaches the cropped-A bound\n";
    out << "  fit residual std: C " << num(o->crop_loss_residual_std, "%.3g") << " (seeds alone "
        << num(o->crop_loss_pure_error_std, "%.3g") << "), cropped A "
        << num(o->cropped_alignment_residual_std, "%.3g") << " (seeds alone "
        << num(o->cropped_alignment_pure_error_std, "%.3g")
        << "); a residual well above the seeds' is the quadratic's lack of fit\n";
    if (o->confirmation)
      out << "  confirmation: condition " << *o->confirmation + 1
          << " was run at the optimum the fit before it predicted\n";
  }
  std::size_t failed = 0;
  for (const auto& r : d.runs)
    if (r.status != "completed") ++failed;
  if (failed > 0) {
    out << failed << " run(s) did not complete:\n";
    for (const auto& r : d.runs)
      if (r.status != "completed") out << "  " << r.folder << ": " << r.status << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace mushy::results
