#include "orchestrator/batch/study_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "support/case_schema.h"

namespace mushy::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using results::ObservableStats;

// Mean and sample standard deviation over the samples, point by point (NaN where any is NaN:
// a mean over the seeds that reached a point would be a different quantity at each point).
void mean_and_spread(const std::vector<const std::vector<double>*>& samples,
                     std::vector<double>& mean, double& spread) {
  mean.clear();
  spread = samples.size() < 2 ? kNaN : 0.0;
  if (samples.empty()) return;
  const std::size_t n = samples.front()->size();
  mean.assign(n, kNaN);
  for (std::size_t k = 0; k < n; ++k) {
    double sum = 0;
    bool finite = true;
    for (const auto* s : samples) {
      if (k >= s->size() || !std::isfinite((*s)[k]))
        finite = false;
      else
        sum += (*s)[k];
    }
    if (!finite) continue;
    const double m = sum / static_cast<double>(samples.size());
    mean[k] = m;
    if (samples.size() >= 2) {
      double ss = 0;
      for (const auto* s : samples) ss += ((*s)[k] - m) * ((*s)[k] - m);
      spread = std::max(spread, std::sqrt(ss / static_cast<double>(samples.size() - 1)));
    }
  }
}

// Largest |a - b| over the points where both are finite; NaN when there is none.
double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = kNaN;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    if (std::isfinite(a[k]) && std::isfinite(b[k]))
      worst = std::isnan(worst) ? std::abs(a[k] - b[k]) : std::max(worst, std::abs(a[k] - b[k]));
  return worst;
}

const ObservableStats* find(const std::vector<ObservableStats>& v, const std::string& name) {
  for (const auto& o : v)
    if (o.name == name) return &o;
  return nullptr;
}

std::string level_list(const results::StudyData& d, const std::vector<std::size_t>& idx) {
  std::string s;
  for (std::size_t i : idx) s += (s.empty() ? "" : ", ") + d.levels[i].level;
  return s;
}

}  // namespace

std::optional<Extrapolation> richardson(double f1, double f2, double f3, double r) {
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (!(r > 1) || e21 == 0 || e32 == 0 || (e21 > 0) != (e32 > 0) || std::abs(e32) <= std::abs(e21))
    return std::nullopt;
  const double p = std::log(e32 / e21) / std::log(r);
  if (!(p > 0.1 && p < 10)) return std::nullopt;
  return Extrapolation{extrapolate(f1, f2, r, p), p};
}

double extrapolate(double f1, double f2, double r, double order) {
  return f1 - (f2 - f1) / (std::pow(r, order) - 1);
}

std::optional<double> geometric_ratio(const std::vector<double>& values, bool smaller_is_accurate) {
  const std::size_t n = values.size();
  if (n < 3) return std::nullopt;
  const double h1 = values[n - 1], h2 = values[n - 2], h3 = values[n - 3];
  if (!(h1 > 0 && h2 > 0 && h3 > 0)) return std::nullopt;
  const double r21 = smaller_is_accurate ? h2 / h1 : h1 / h2;
  const double r32 = smaller_is_accurate ? h3 / h2 : h2 / h3;
  if (!(r21 > 1) || std::abs(r32 / r21 - 1) > 1e-6) return std::nullopt;
  return r21;
}

void analyse_study(results::StudyData& d,
                   const std::vector<std::optional<results::RunObservables>>& observed) {
  // Each run's own values.
  for (std::size_t i = 0; i < d.runs.size(); ++i) {
    auto& run = d.runs[i];
    run.observables.clear();
    if (i < observed.size() && observed[i]) {
      run.dem_steps = observed[i]->dem_steps;
      for (const auto& o : observed[i]->observables) {
        ObservableStats s;
        s.name = o.name;
        s.unit = o.unit;
        s.curve_mean = o.curve;
        s.end_mean = o.end;
        s.curve_spread = s.end_spread = 0;
        run.observables.push_back(s);
      }
    }
  }
  // Per level: means and spreads over the completed seeds, and the costs.
  for (std::size_t li = 0; li < d.levels.size(); ++li) {
    auto& level = d.levels[li];
    level.observables.clear();
    std::vector<const results::StudyRun*> done;
    for (const auto& run : d.runs)
      if (run.level_index == li && run.status == "completed" && !run.observables.empty())
        done.push_back(&run);
    level.completed = done.size();
    level.cpu_time = level.wall_time = level.dem_steps = done.empty() ? kNaN : 0.0;
    for (const auto* run : done) {
      level.cpu_time += run->cpu_time / static_cast<double>(done.size());
      level.wall_time += run->wall_time / static_cast<double>(done.size());
      level.dem_steps += run->dem_steps / static_cast<double>(done.size());
    }
    if (done.empty()) continue;
    for (std::size_t k = 0; k < done.front()->observables.size(); ++k) {
      ObservableStats s;
      s.name = done.front()->observables[k].name;
      s.unit = done.front()->observables[k].unit;
      std::vector<const std::vector<double>*> curves, ends;
      for (const auto* run : done) {
        curves.push_back(&run->observables[k].curve_mean);
        ends.push_back(&run->observables[k].end_mean);
      }
      mean_and_spread(curves, s.curve_mean, s.curve_spread);
      mean_and_spread(ends, s.end_mean, s.end_spread);
      level.observables.push_back(s);
    }
  }
  // Per knob: the reference, then the errors against it.
  for (auto& knob : d.knobs) {
    knob.reference_values.clear();
    knob.observed_order = kNaN;
    std::vector<std::size_t> usable;
    for (std::size_t li : knob.levels)
      if (d.levels[li].completed > 0) usable.push_back(li);
    if (usable.empty()) {
      knob.reference = "none: no level of " + knob.key + " completed";
      continue;
    }
    const std::size_t best = usable.back();
    for (std::size_t li : knob.levels) d.levels[li].reference = li == best;
    knob.reference_values = d.levels[best].observables;
    knob.reference = "level " + d.levels[best].level + " (the most accurate)";

    const KeySpec* spec = find_key_spec(knob.key);
    std::vector<double> values;
    for (std::size_t li : usable) values.push_back(d.levels[li].value);
    const bool directed =
        spec && (spec->knob == Knob::kSmallerIsAccurate || spec->knob == Knob::kLargerIsAccurate);
    const auto ratio =
        directed ? geometric_ratio(values, spec->knob == Knob::kSmallerIsAccurate) : std::nullopt;
    if (ratio) {
      const std::size_t n = usable.size();
      const auto& l1 = d.levels[usable[n - 1]];
      const auto& l2 = d.levels[usable[n - 2]];
      const auto& l3 = d.levels[usable[n - 3]];
      const auto* a1 = find(l1.observables, "alignment");
      const auto* a2 = find(l2.observables, "alignment");
      const auto* a3 = find(l3.observables, "alignment");
      std::optional<Extrapolation> ex;
      if (a1 && a2 && a3 && !a1->end_mean.empty() && !a2->end_mean.empty() && !a3->end_mean.empty())
        ex = richardson(a1->end_mean[0], a2->end_mean[0], a3->end_mean[0], *ratio);
      // Differences inside the seed noise say nothing of an order.
      const double noise = std::max(
          {a1 ? a1->end_spread : 0.0, a2 ? a2->end_spread : 0.0, a3 ? a3->end_spread : 0.0});
      if (ex && std::isfinite(noise) && std::abs(a3->end_mean[0] - a2->end_mean[0]) <= noise)
        ex.reset();
      const std::string from = level_list(d, {usable[n - 3], usable[n - 2], usable[n - 1]});
      if (ex) {
        knob.observed_order = ex->order;
        knob.reference = "Richardson extrapolation from " + from + " (observed order of A " +
                         format_short(ex->order) + ")";
        for (std::size_t k = 0; k < knob.reference_values.size(); ++k) {
          auto& ref = knob.reference_values[k];
          const auto* f2 = find(l2.observables, ref.name);
          auto extrap = [&](std::vector<double>& v, const std::vector<double>& w) {
            for (std::size_t j = 0; j < v.size() && j < w.size(); ++j)
              v[j] = std::isfinite(v[j]) && std::isfinite(w[j])
                         ? extrapolate(v[j], w[j], *ratio, ex->order)
                         : kNaN;
          };
          if (f2) {
            extrap(ref.curve_mean, f2->curve_mean);
            extrap(ref.end_mean, f2->end_mean);
          }
        }
        for (std::size_t li : knob.levels) d.levels[li].reference = false;
      } else {
        knob.reference += "; Richardson from " + from +
                          " not applicable (the final A does not converge monotonically beyond "
                          "the seed spread)";
      }
    }
    auto set_errors = [&](std::vector<ObservableStats>& obs) {
      for (auto& o : obs) {
        const auto* ref = find(knob.reference_values, o.name);
        o.curve_error = ref ? max_difference(o.curve_mean, ref->curve_mean) : kNaN;
        o.end_error = ref ? max_difference(o.end_mean, ref->end_mean) : kNaN;
      }
    };
    for (std::size_t li : knob.levels) set_errors(d.levels[li].observables);
    for (auto& run : d.runs)
      if (run.knob == knob.key) set_errors(run.observables);
  }
}

}  // namespace mushy::batch
