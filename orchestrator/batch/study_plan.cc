#include "orchestrator/batch/study_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "orchestrator/batch/batch_folder.h"
#include "support/case.h"
#include "support/case_schema.h"

namespace mushy::batch {
namespace {

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// The level as a number, for ordering it: SI for quantities; NaN for enumerations and text.
double level_value(const Case& c, const KeySpec& spec) {
  switch (spec.kind) {
    case KeyKind::kQuantity:
    case KeyKind::kPercent:
      return c.has(spec.full_name()) ? c.quantity(spec.full_name())
                                     : std::numeric_limits<double>::quiet_NaN();
    case KeyKind::kNumber:
      return c.number(spec.full_name());
    case KeyKind::kInteger:
      return static_cast<double>(c.integer(spec.full_name()));
    default:
      return std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace

Vary parse_vary(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--vary " + spec +
                                ": write KEY=v1,v2,... (e.g. --vary time.safety=0.3,0.1,0.03)");
  Vary v{trim(spec.substr(0, eq)), {}};
  std::string rest = spec.substr(eq + 1);
  std::size_t start = 0;
  while (true) {
    const auto comma = rest.find(',', start);
    const std::string level = trim(rest.substr(start, comma - start));
    if (level.empty())
      throw std::invalid_argument("--vary " + spec +
                                  ": an empty level (levels are separated by "
                                  "commas, e.g. " +
                                  v.key + "=1e8,1e7)");
    if (std::find(v.levels.begin(), v.levels.end(), level) != v.levels.end())
      throw std::invalid_argument("--vary " + spec + ": level " + level + " is given twice");
    v.levels.push_back(level);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return v;
}

StudyPlan make_study_plan(const StudyOptions& options) {
  if (options.vary.empty())
    throw std::invalid_argument(
        "give at least one --vary KEY=v1,v2,... (mushy keys marks the "
        "approximation knobs)");
  if (options.seeds == 0 || options.seeds > 1000)
    throw std::invalid_argument("--seeds " + std::to_string(options.seeds) + ": allowed 1 to 1000");
  const Case base = Case::load(options.case_file.string(), options.sets);
  StudyPlan plan;
  plan.data.case_name = base.string("run.name");
  plan.data.case_file = options.case_file.string();
  plan.data.sets = options.sets;
  plan.out = options.out.empty() ? std::filesystem::path(base.string("run.output_dir")) /
                                       (plan.data.case_name + "_study")
                                 : options.out;
  for (double r = 0; r <= base.quantity("stroke.final_reduction") + 1e-9; r += 0.05)
    plan.data.reductions.push_back(std::round(r * 100) / 100);

  std::set<std::string> keys;
  std::vector<std::string> resolved;  // per level: the case as its runs take it
  std::vector<std::string> names;
  for (const auto& s : case_schema()) names.push_back(s.full_name());
  for (const auto& v : options.vary) {
    const KeySpec* spec = find_key_spec(v.key);
    if (!spec) {
      const std::string near = closest_name(v.key, names);
      throw std::invalid_argument("--vary " + v.key + ": no such case key" +
                                  (near.empty() ? "" : " (did you mean " + near + "?)") +
                                  "; mushy keys lists them");
    }
    if (v.key == "run.seed" || v.key == "run.name" || v.key == "run.output_dir")
      throw std::invalid_argument("--vary " + v.key +
                                  ": the study sets it itself (seeds: --seeds N)");
    if (!keys.insert(v.key).second)
      throw std::invalid_argument("--vary " + v.key + " is given twice");
    results::StudyKnob knob;
    knob.key = v.key;
    knob.observed_order = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::size_t> order;
    for (const auto& level : v.levels) {
      std::vector<std::string> sets = options.sets;
      sets.push_back(v.key + "=" + level);
      const Case c = Case::load(options.case_file.string(), sets);  // throws naming the level
      results::StudyLevel l;
      l.knob = v.key;
      l.level = level;
      l.value = level_value(c, *spec);
      order.push_back(plan.data.levels.size());
      plan.data.levels.push_back(l);
      resolved.push_back(case_identity(c));
    }
    // Least to most accurate, as the knob's direction says (as listed when it has none).
    const bool numeric = std::all_of(order.begin(), order.end(), [&](std::size_t i) {
      return std::isfinite(plan.data.levels[i].value);
    });
    if (numeric && spec->knob == Knob::kSmallerIsAccurate)
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return plan.data.levels[a].value > plan.data.levels[b].value;
      });
    else if (numeric && spec->knob == Knob::kLargerIsAccurate)
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return plan.data.levels[a].value < plan.data.levels[b].value;
      });
    knob.levels = order;
    plan.data.knobs.push_back(knob);
  }

  std::map<std::string, std::size_t> first_level;  // resolved case -> the level that runs it
  for (std::size_t li = 0; li < plan.data.levels.size(); ++li) {
    const auto& l = plan.data.levels[li];
    const auto [same, fresh] = first_level.emplace(resolved[li], li);
    for (uint64_t seed = 1; seed <= options.seeds; ++seed) {
      results::StudyRun run;
      run.knob = l.knob;
      run.level = l.level;
      run.level_index = li;
      run.seed = seed;
      if (!fresh) {
        // The same case as an earlier level's: its runs are these.
        const std::size_t job = plan.run_job[same->second * options.seeds + (seed - 1)];
        run.folder = plan.data.runs[same->second * options.seeds + (seed - 1)].folder;
        plan.data.runs.push_back(run);
        plan.run_job.push_back(job);
        continue;
      }
      run.folder = "runs/" + folder_name(l.knob + "=" + l.level) + "_seed" + std::to_string(seed);
      PoolJob job;
      job.label = l.knob + "=" + l.level + ", seed " + std::to_string(seed);
      job.folder = plan.out / run.folder;
      job.case_file = options.case_file;
      job.sets = options.sets;
      job.sets.push_back(l.knob + "=" + l.level);
      job.sets.push_back("run.seed=" + std::to_string(seed));
      plan.data.runs.push_back(run);
      plan.run_job.push_back(plan.jobs.size());
      plan.jobs.push_back(job);
    }
  }
  for (auto& l : plan.data.levels) l.runs = options.seeds;
  return plan;
}

}  // namespace mushy::batch
