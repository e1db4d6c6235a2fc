#include "orchestrator/batch/sweep_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mushy::batch {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void mean_spread(const std::vector<double>& v, double& mean, double& spread) {
  mean = spread = kNaN;
  if (v.empty()) return;
  double sum = 0;
  for (double x : v) sum += x;
  mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  spread = std::sqrt(ss / static_cast<double>(v.size() - 1));
}

bool usable(const ConditionStats& s) {
  return s.completed > 0 && std::isfinite(s.crop_loss) && std::isfinite(s.cropped_alignment);
}

}  // namespace

std::string describe(const Settings& s) {
  if (s.empty()) return "the case as it is";
  std::string out;
  for (const auto& [k, v] : s) out += (out.empty() ? "" : ", ") + k + "=" + v;
  return out;
}

ConditionStats condition_stats(const std::vector<SeedValues>& completed, std::size_t runs) {
  ConditionStats s;
  s.runs = runs;
  s.completed = completed.size();
  std::vector<double> c, ac, a, load;
  for (const auto& v : completed) {
    c.push_back(v.crop_loss);
    ac.push_back(v.cropped_alignment);
    a.push_back(v.alignment);
    load.push_back(v.peak_die_load);
  }
  mean_spread(c, s.crop_loss, s.crop_loss_spread);
  mean_spread(ac, s.cropped_alignment, s.cropped_alignment_spread);
  mean_spread(a, s.alignment, s.alignment_spread);
  mean_spread(load, s.peak_die_load, s.peak_die_load_spread);
  return s;
}

Choice choose_best(const std::vector<ConditionStats>& stats,
                   const std::vector<std::size_t>& candidates, std::optional<double> bound) {
  Choice best;
  for (std::size_t i : candidates) {
    const auto& s = stats[i];
    if (!usable(s) || (bound && s.cropped_alignment < *bound)) continue;
    if (!best.index) {
      best.index = i;
      continue;
    }
    // Equal loss: the better aligned.
    const auto& b = stats[*best.index];
    if (s.crop_loss < b.crop_loss ||
        (s.crop_loss == b.crop_loss && s.cropped_alignment > b.cropped_alignment))
      best.index = i;
  }
  if (best.index || !bound) return best;
  best.meets_bound = false;
  for (std::size_t i : candidates)
    if (usable(stats[i]) &&
        (!best.index || stats[i].cropped_alignment > stats[*best.index].cropped_alignment))
      best.index = i;
  return best;
}

std::vector<std::size_t> pareto_front(const std::vector<ConditionStats>& stats) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < stats.size(); ++i) {
    if (!usable(stats[i])) continue;
    bool dominated = false;
    for (std::size_t j = 0; j < stats.size() && !dominated; ++j) {
      if (j == i || !usable(stats[j])) continue;
      const auto &a = stats[i], &b = stats[j];
      dominated = b.crop_loss <= a.crop_loss && b.cropped_alignment >= a.cropped_alignment &&
                  (b.crop_loss < a.crop_loss || b.cropped_alignment > a.cropped_alignment);
    }
    if (!dominated) front.push_back(i);
  }
  std::stable_sort(front.begin(), front.end(), [&](std::size_t a, std::size_t b) {
    return stats[a].crop_loss < stats[b].crop_loss;
  });
  return front;
}

std::vector<Settings> grid_conditions(const std::vector<SweepFactor>& factors) {
  std::vector<Settings> out{{}};
  for (const auto& f : factors) {
    std::vector<Settings> next;
    for (const auto& s : out)
      for (const auto& level : f.levels) {
        Settings t = s;
        t.emplace_back(f.key, level);
        next.push_back(t);
      }
    out = next;
  }
  return out;
}

}  // namespace mushy::batch
