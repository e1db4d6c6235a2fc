#include "orchestrator/batch/sweep_command.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>

#include "orchestrator/batch/batch_folder.h"
#include "orchestrator/batch/run_pool.h"
#include "orchestrator/batch/surface_optimiser.h"
#include "orchestrator/batch/sweep_analysis.h"
#include "orchestrator/results/run_observables.h"
#include "orchestrator/results/sweep_data.h"
#include "orchestrator/results/sweep_plots.h"
#include "support/case.h"

namespace mushy::batch {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One run of the sweep: a condition at a seed, and the pool job that makes it (shared by
// conditions that are the same case).
struct Planned {
  std::size_t condition;
  uint64_t seed;
  std::size_t job;
};

class Sweep {
 public:
  Sweep(SweepSpec spec, const SweepCommand& command, std::ostream& out)
      : spec_(std::move(spec)), command_(command), out_(out) {}

  void set_out(fs::path dir) { dir_ = std::move(dir); }

  // The case with a condition's settings at a seed; throws CaseError for a bad level.
  Case load(const Settings& s, uint64_t seed) const {
    std::vector<std::string> sets = spec_.sets;
    for (const auto& [k, v] : s) sets.push_back(k + "=" + v);
    sets.push_back("run.seed=" + std::to_string(seed));
    return Case::load(spec_.case_file.string(), sets);
  }

  // Adds a condition's runs (reusing any job of the same case); its index.
  std::size_t add(const Settings& s, std::size_t stage) {
    const std::size_t index = conditions_.size();
    conditions_.push_back(s);
    stages_.push_back(stage);
    for (uint64_t seed = 1; seed <= spec_.seeds; ++seed) {
      const Case c = load(s, seed);
      const auto [it, fresh] = job_of_.emplace(case_identity(c), jobs_.size());
      if (fresh) {
        PoolJob job;
        job.label = describe(s) + ", seed " + std::to_string(seed);
        std::string name;
        for (const auto& [k, v] : s) name += (name.empty() ? "" : "_") + folder_name(k + "=" + v);
        job.folder =
            dir_ / "runs" / ((name.empty() ? "case" : name) + "_seed" + std::to_string(seed));
        job.case_file = spec_.case_file;
        job.sets = spec_.sets;
        for (const auto& [k, v] : s) job.sets.push_back(k + "=" + v);
        job.sets.push_back("run.seed=" + std::to_string(seed));
        jobs_.push_back(job);
        done_.emplace_back();
        ran_.push_back(false);
      }
      planned_.push_back({index, seed, it->second});
    }
    return index;
  }

  // Runs every job not run yet.
  void run_pending() {
    std::vector<PoolJob> todo;
    std::vector<std::size_t> which;
    for (std::size_t j = 0; j < jobs_.size(); ++j)
      if (!ran_[j]) {
        todo.push_back(jobs_[j]);
        which.push_back(j);
      }
    if (todo.empty()) return;
    PoolOptions pool;
    pool.jobs = command_.jobs;
    pool.say = [this](const std::string& line) { out_ << line << "\n" << std::flush; };
    const auto results = run_pool(todo, pool);
    for (std::size_t k = 0; k < which.size(); ++k) {
      done_[which[k]] = results[k];
      ran_[which[k]] = true;
    }
  }

  // The seeds' values of a condition's completed runs (read once per job).
  std::vector<SeedValues> values(std::size_t condition) {
    std::vector<SeedValues> v;
    for (const auto& p : planned_)
      if (p.condition == condition)
        if (const auto x = read(p.job)) v.push_back(*x);
    return v;
  }

  std::optional<SeedValues> read(std::size_t job) {
    if (const auto it = read_.find(job); it != read_.end()) return it->second;
    std::optional<SeedValues> v;
    if (done_[job].status == "completed") try {
        const auto o = results::read_run_observables(jobs_[job].folder / "results.h5", {});
        auto end = [&](const char* name) {
          for (const auto& x : o.observables)
            if (x.name == name && !x.end.empty()) return x.end[0];
          return kNaN;
        };
        v = SeedValues{end("crop_loss"), end("alignment_cropped"), end("alignment"),
                       o.peak_die_load};
      } catch (const std::exception& e) {
        done_[job].status = std::string("failed: its results cannot be read: ") + e.what();
      }
    read_[job] = v;
    return v;
  }

  ConditionStats stats(std::size_t condition) {
    return condition_stats(values(condition), spec_.seeds);
  }

  results::SweepData data() {
    results::SweepData d;
    d.sweep_file = spec_.file.string();
    d.case_file = spec_.case_file.string();
    d.strategy = spec_.strategy;
    d.sets = spec_.sets;
    for (const auto& f : spec_.factors) d.factors.push_back(f.key);
    d.min_cropped_alignment = spec_.min_cropped_alignment;
    std::vector<ConditionStats> all;
    for (std::size_t i = 0; i < conditions_.size(); ++i) all.push_back(stats(i));
    for (std::size_t i = 0; i < conditions_.size(); ++i) {
      results::SweepConditionRecord r;
      for (const auto& f : spec_.factors) {
        std::string level;
        for (const auto& [k, v] : conditions_[i])
          if (k == f.key) level = v;
        r.levels.push_back(level);
      }
      const auto& s = all[i];
      r.stage = stages_[i];
      r.runs = s.runs;
      r.completed = s.completed;
      r.crop_loss = s.crop_loss;
      r.crop_loss_spread = s.crop_loss_spread;
      r.cropped_alignment = s.cropped_alignment;
      r.cropped_alignment_spread = s.cropped_alignment_spread;
      r.alignment = s.alignment;
      r.alignment_spread = s.alignment_spread;
      r.peak_die_load = s.peak_die_load;
      r.peak_die_load_spread = s.peak_die_load_spread;
      d.conditions.push_back(r);
    }
    for (std::size_t i : pareto_front(all)) d.conditions[i].pareto = true;
    std::vector<std::size_t> every(conditions_.size());
    for (std::size_t i = 0; i < every.size(); ++i) every[i] = i;
    const Choice best = choose_best(all, every, spec_.min_cropped_alignment);
    d.best = best.index;
    d.best_meets_bound = best.meets_bound;
    for (const auto& p : planned_) {
      results::SweepRunRecord r;
      r.condition = p.condition;
      r.seed = p.seed;
      r.folder = fs::relative(jobs_[p.job].folder, dir_).string();
      r.status = done_[p.job].status;
      r.cpu_time = done_[p.job].cpu_time;
      r.wall_time = done_[p.job].wall_time;
      const auto v = read(p.job);
      r.crop_loss = v ? v->crop_loss : kNaN;
      r.cropped_alignment = v ? v->cropped_alignment : kNaN;
      r.alignment = v ? v->alignment : kNaN;
      r.peak_die_load = v ? v->peak_die_load : kNaN;
      d.runs.push_back(r);
    }
    return d;
  }

  // A condition's completed seeds' C and cropped A.
  std::pair<std::vector<double>, std::vector<double>> objective_values(std::size_t condition) {
    std::vector<double> c, a;
    for (const auto& v : values(condition)) {
      c.push_back(v.crop_loss);
      a.push_back(v.cropped_alignment);
    }
    return {c, a};
  }

  std::size_t failed_jobs() const {
    std::size_t n = 0;
    for (std::size_t j = 0; j < jobs_.size(); ++j)
      if (ran_[j] && done_[j].status != "completed") ++n;
    return n;
  }
  const std::vector<PoolJob>& jobs() const { return jobs_; }
  const Settings& condition(std::size_t i) const { return conditions_[i]; }

 private:
  SweepSpec spec_;
  const SweepCommand& command_;
  std::ostream& out_;
  fs::path dir_;
  std::vector<Settings> conditions_;
  std::vector<std::size_t> stages_;
  std::vector<Planned> planned_;
  std::vector<PoolJob> jobs_;
  std::vector<PoolResult> done_;
  std::vector<bool> ran_;
  std::map<std::string, std::size_t> job_of_;
  std::map<std::size_t, std::optional<SeedValues>> read_;
};

// optimise: a coded point (each factor's range at [-1, 1]) as the condition's settings.
Settings settings_at(const SweepSpec& spec, const std::vector<double>& coded) {
  Settings s;
  for (std::size_t k = 0; k < spec.factors.size(); ++k) {
    const auto& f = spec.factors[k];
    s.emplace_back(f.key, f.level_at(f.value_at(coded[k])));
  }
  return s;
}

OptimiserSettings optimiser_settings(const SweepSpec& spec) {
  OptimiserSettings o;
  o.dimension = spec.factors.size();
  o.budget = spec.budget;
  o.min_cropped_alignment = spec.min_cropped_alignment;
  return o;
}

// The search of strategy "optimise": the design, a condition per round, the confirmation; the
// final surfaces' optimum in physical units.
std::optional<results::SweepOptimum> optimise(const SweepSpec& spec, Sweep& sweep,
                                              std::ostream& out) {
  SurfaceOptimiser opt(optimiser_settings(spec));
  std::optional<std::size_t> confirmation;
  std::map<std::vector<double>, std::size_t> condition_at;  // a point asked again is not rerun
  for (std::size_t round = 0;; ++round) {
    const auto points = opt.ask();
    if (points.empty()) break;
    std::vector<std::size_t> index;
    for (const auto& x : points) {
      const auto it = condition_at.find(x);
      index.push_back(it != condition_at.end() ? it->second
                                               : sweep.add(settings_at(spec, x), round));
      condition_at.emplace(x, index.back());
    }
    sweep.run_pending();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const auto [c, a] = sweep.objective_values(index[k]);
      opt.tell(points[k], c, a);
    }
    if (opt.confirming()) confirmation = index.front();
    out << (round == 0 ? "design: " + std::to_string(points.size()) + " conditions run"
                       : std::string(opt.confirming() ? "confirmation" : "round ") +
                             (opt.confirming() ? "" : std::to_string(round)) + ": " +
                             describe(sweep.condition(index.front())))
        << "\n";
  }
  const auto o = opt.optimum();
  if (!o) return std::nullopt;
  results::SweepOptimum r;
  for (std::size_t k = 0; k < spec.factors.size(); ++k) {
    const auto& f = spec.factors[k];
    r.values.push_back(f.value_at(o->coded[k]));
    r.spreads.push_back(f.spread_at(o->coded[k], o->coded_spread[k]));
    r.units.push_back(spec.factors[k].unit);
  }
  r.crop_loss = o->crop_loss;
  r.crop_loss_se = o->crop_loss_se;
  r.cropped_alignment = o->cropped_alignment;
  r.cropped_alignment_se = o->cropped_alignment_se;
  r.meets_bound = o->meets_bound;
  r.crop_loss_residual_std = o->crop_loss_residual_std;
  r.crop_loss_pure_error_std = o->crop_loss_pure_error_std;
  r.cropped_alignment_residual_std = o->cropped_alignment_residual_std;
  r.cropped_alignment_pure_error_std = o->cropped_alignment_pure_error_std;
  r.points = o->points;
  r.observations = o->observations;
  r.confirmation = confirmation;
  for (std::size_t k = 0; k < spec.factors.size(); ++k) {
    const auto [lo, hi] = *spec.factors[k].range;
    r.ranges.emplace_back(lo, hi);
    const auto p = opt.profile(o->coded, k);
    if (!p) continue;
    results::SweepProfile q;
    for (double c : p->coded) q.value.push_back(spec.factors[k].value_at(c));
    q.crop_loss = p->crop_loss;
    q.crop_loss_se = p->crop_loss_se;
    q.cropped_alignment = p->cropped_alignment;
    q.cropped_alignment_se = p->cropped_alignment_se;
    r.profiles.push_back(std::move(q));
  }
  return r;
}

std::string identity(const SweepSpec& s) {
  std::string id = "case " + fs::absolute(s.case_file).lexically_normal().string() + "\n";
  for (const auto& set : s.sets) id += "set " + set + "\n";
  return id;
}

}  // namespace

int run_sweep(const SweepCommand& command, std::ostream& out, std::ostream& err) {
  SweepSpec spec;
  fs::path dir;
  try {
    spec = read_sweep_spec(command.file);
    spec.sets.insert(spec.sets.end(), command.sets.begin(), command.sets.end());
    if (command.seeds > 0) spec.seeds = command.seeds;
    // Every level against the case before anything starts.
    const Case base = Case::load(spec.case_file.string(), spec.sets);
    if (spec.strategy == "optimise") (void)SurfaceOptimiser(optimiser_settings(spec));
    for (const auto& f : spec.factors)
      for (const auto& l : f.checked_levels()) {
        std::vector<std::string> sets = spec.sets;
        sets.push_back(f.key + "=" + l);
        (void)Case::load(spec.case_file.string(), sets);
      }
    fs::path stem = command.file.stem();  // thesis_study.sweep.toml: thesis_study
    if (stem.extension() == ".sweep") stem = stem.stem();
    dir = command.out.empty() ? fs::path(base.string("run.output_dir")) / (stem.string() + "_sweep")
                              : command.out;
  } catch (const std::exception& e) {
    err << "mushy sweep: " << e.what() << "\n";
    return 2;
  }
  Sweep sweep(spec, command, out);
  sweep.set_out(dir);
  try {
    if (command.dry_run) {
      if (spec.strategy == "grid") {
        for (const auto& s : grid_conditions(spec.factors)) sweep.add(s, 0);
      } else if (spec.strategy == "optimise") {
        SurfaceOptimiser opt(optimiser_settings(spec));
        for (const auto& x : opt.ask()) sweep.add(settings_at(spec, x), 0);
      } else {
        for (const auto& l : spec.factors.front().levels) sweep.add({{spec.factors[0].key, l}}, 0);
      }
      out << "would run " << sweep.jobs().size() << " runs into " << dir.string() << "/";
      if (spec.strategy == "one-factor" && spec.factors.size() > 1)
        out << " for the first factor; then each next factor's levels at the earlier ones' "
               "chosen levels (known when they have run)";
      if (spec.strategy == "optimise") {
        const std::size_t design = SurfaceOptimiser::design_size(spec.factors.size());
        out << " for the design; then up to "
            << SurfaceOptimiser(optimiser_settings(spec)).budget() - design
            << " more conditions, each chosen from the fits of those before (the last at their "
               "optimum), "
            << spec.seeds << " runs each";
      }
      out << ":\n";
      for (const auto& j : sweep.jobs())
        out << "  " << j.label << "  -> " << j.folder.string() << "\n";
      return 0;
    }
    if (!claim_folder(dir, "sweep.identity", identity(spec), "sweep", err)) return 2;
    out << "mushy sweep: " << spec.strategy << " over " << spec.factors.size() << " factor(s), "
        << spec.seeds << " seed(s) each, into " << dir.string() << "/\n";
    std::optional<results::SweepOptimum> optimum;
    if (spec.strategy == "grid") {
      for (const auto& s : grid_conditions(spec.factors)) sweep.add(s, 0);
      sweep.run_pending();
    } else if (spec.strategy == "optimise") {
      optimum = optimise(spec, sweep, out);
      if (!optimum)
        err << "mushy sweep: too few conditions completed to fit the response surfaces: no "
               "optimum\n";
    } else {
      Settings chosen;
      for (std::size_t k = 0; k < spec.factors.size(); ++k) {
        std::vector<std::size_t> stage;
        for (const auto& l : spec.factors[k].levels) {
          Settings s = chosen;
          s.emplace_back(spec.factors[k].key, l);
          stage.push_back(sweep.add(s, k));
        }
        sweep.run_pending();
        std::vector<ConditionStats> st;
        for (std::size_t i = 0; i <= stage.back(); ++i) st.push_back(sweep.stats(i));
        const Choice c = choose_best(st, stage, spec.min_cropped_alignment);
        if (!c.index) {
          err << "mushy sweep: no run of stage " << k + 1 << " (" << spec.factors[k].key
              << ") completed: the later stages are not run\n";
          break;
        }
        chosen = sweep.condition(*c.index);
        out << "stage " << k + 1 << ": " << spec.factors[k].key << " = " << chosen.back().second
            << " chosen" << (c.meets_bound ? "" : " (no level reaches the cropped-A bound)")
            << "\n";
      }
    }
    auto d = sweep.data();
    d.optimum = optimum;
    results::write_sweep_h5(d, (dir / "sweep.h5").string());
    results::write_sweep_text(d, (dir / "sweep.txt").string());
    std::ifstream table(dir / "sweep.txt");
    out << table.rdbuf();
    out << "wrote " << (dir / "sweep.h5").string() << ", " << (dir / "sweep.txt").string();
    // The plots come last: without them the numbers are all there.
    try {
      for (const auto& png : results::write_sweep_plots(d, dir)) out << ", " << png.string();
      out << "\n";
    } catch (const std::exception& e) {
      out << "\n";
      err << "mushy sweep: no plots: " << e.what() << "\n";
    }
  } catch (const CaseError& e) {
    err << "mushy sweep: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "mushy sweep: " << e.what() << "\n";
    return 1;
  }
  if (const std::size_t failed = sweep.failed_jobs(); failed > 0) {
    err << "mushy sweep: " << failed << " of " << sweep.jobs().size()
        << " runs did not complete (sweep.txt lists them; the sweep is over the others)\n";
    return 1;
  }
  return 0;
}

}  // namespace mushy::batch
