#include "orchestrator/batch/sweep_spec.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "support/case.h"
#include "support/case_schema.h"

namespace mushy::batch {
namespace {

// A TOML value as the text --set takes: strings as they are, numbers in their shortest form.
std::string as_set_text(const toml::node& n, const std::string& where) {
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* d = n.as_floating_point()) return format_double(d->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* a = n.as_array()) {  // as --set takes a list: [10 %,20 %]
    std::string text = "[";
    for (const auto& e : *a) {
      if (e.is_array()) break;
      text += (text.size() > 1 ? "," : "") + as_set_text(e, where);
    }
    if (std::all_of(a->begin(), a->end(), [](const toml::node& e) { return !e.is_array(); }))
      return text + "]";
  }
  throw std::invalid_argument(where +
                              ": a value is a string (\"50 %\"), a number, a boolean or a list "
                              "of them");
}

}  // namespace

std::string SweepFactor::level_at(double value) const {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return unit.empty() ? std::string(text) : std::string(text) + " " + unit;
}

double SweepFactor::value_at(double coded) const {
  const auto [lo, hi] = *range;
  const double t = 0.5 * (coded + 1);
  return log_scale ? lo * std::pow(hi / lo, t) : lo + t * (hi - lo);
}

double SweepFactor::spread_at(double coded, double spread) const {
  return 0.5 * (value_at(coded + spread) - value_at(coded - spread));
}

std::vector<std::string> SweepFactor::checked_levels() const {
  if (!range || !levels.empty()) return levels;
  return {level_at(range->first), level_at(range->second)};
}

SweepSpec read_sweep_spec(const std::filesystem::path& file) {
  const std::string f = file.string();
  toml::table t;
  try {
    t = toml::parse_file(f);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(f + ":" + std::to_string(e.source().begin.line) + ": " +
                                std::string(e.description()));
  }
  static const std::set<std::string> known = {"case", "seeds",    "strategy", "objective",
                                              "set",  "optimise", "factors"};
  for (const auto& [k, v] : t)
    if (!known.count(std::string(k.str())))
      throw std::invalid_argument(f + ": unknown entry '" + std::string(k.str()) +
                                  "' (allowed: case, seeds, strategy, [objective], [set], "
                                  "[optimise], [[factors]])");
  SweepSpec s;
  s.file = file;
  const auto case_name = t["case"].value<std::string>();
  if (!case_name)
    throw std::invalid_argument(f +
                                ": case = \"<case file>\" is missing (relative to the sweep "
                                "file, e.g. case = \"../plane_strain_capsule.toml\")");
  s.case_file = (file.parent_path() / *case_name).lexically_normal();
  if (!std::filesystem::exists(s.case_file))
    throw std::invalid_argument(f + ": case " + s.case_file.string() + " does not exist");
  if (const auto* n = t.get("seeds")) {
    const auto v = n->value<int64_t>();
    if (!v || *v < 1 || *v > 1000)
      throw std::invalid_argument(f + ": seeds must be an integer in [1, 1000]");
    s.seeds = static_cast<std::size_t>(*v);
  }
  if (const auto* n = t.get("strategy")) {
    const auto v = n->value<std::string>();
    if (!v || (*v != "one-factor" && *v != "grid" && *v != "optimise"))
      throw std::invalid_argument(f +
                                  ": strategy must be \"one-factor\" (the thesis's: each "
                                  "factor's best level before the next), \"grid\" (full "
                                  "factorial) or \"optimise\" (a response-surface search over "
                                  "factor ranges)");
    s.strategy = *v;
  }
  const bool optimise = s.strategy == "optimise";
  if (const auto* o = t.get("optimise")) {
    const auto* ot = o->as_table();
    if (!ot || !optimise)
      throw std::invalid_argument(f +
                                  ": [optimise] is for strategy = \"optimise\" (a table with "
                                  "budget = <conditions>)");
    for (const auto& [k, v] : *ot) {
      if (k.str() != "budget")
        throw std::invalid_argument(f + ": [optimise] " + std::string(k.str()) +
                                    ": unknown (allowed: budget)");
      const auto b = v.value<int64_t>();
      if (!b || *b < 2 || *b > 10000)
        throw std::invalid_argument(f +
                                    ": [optimise] budget (conditions, each run at every "
                                    "seed) must be an integer in [2, 10000]");
      s.budget = static_cast<std::size_t>(*b);
    }
  }
  if (const auto* o = t.get_as<toml::table>("objective")) {
    for (const auto& [k, v] : *o) {
      if (k.str() != "min_cropped_alignment")
        throw std::invalid_argument(f + ": [objective] " + std::string(k.str()) +
                                    ": unknown (allowed: min_cropped_alignment)");
      const auto a = v.value<double>();
      if (!a || !(*a >= 0 && *a <= 1))
        throw std::invalid_argument(f + ": [objective] min_cropped_alignment must be in [0, 1]");
      s.min_cropped_alignment = *a;
    }
  }
  if (const auto* set = t.get_as<toml::table>("set"))
    for (const auto& [k, v] : *set)
      s.sets.push_back(std::string(k.str()) + "=" +
                       as_set_text(v, f + ": [set] " + std::string(k.str())));
  const auto* factors = t.get_as<toml::array>("factors");
  if (!factors || factors->empty())
    throw std::invalid_argument(f +
                                ": no [[factors]] (each: key = \"<case key>\", levels = "
                                "[...])");
  std::set<std::string> keys;
  for (const auto& node : *factors) {
    const auto* ft = node.as_table();
    const auto key = ft ? (*ft)["key"].value<std::string>() : std::nullopt;
    const auto* levels = ft ? ft->get_as<toml::array>("levels") : nullptr;
    const auto* range = ft ? ft->get_as<toml::array>("range") : nullptr;
    if (!key || (!levels && !range) || (levels && range) || (levels && levels->empty()))
      throw std::invalid_argument(f +
                                  ": each [[factors]] needs key = \"<case key>\" and either "
                                  "levels = [...] (at least one) or range = [lo, hi] with unit");
    for (const auto& [k, v] : *ft)
      if (k.str() != "key" && k.str() != "levels" && k.str() != "range" && k.str() != "unit" &&
          k.str() != "count" && k.str() != "scale")
        throw std::invalid_argument(f + ": factor " + *key + ": unknown entry '" +
                                    std::string(k.str()) +
                                    "' (allowed: key, levels, range, unit, count, scale)");
    if (!find_key_spec(*key))
      throw std::invalid_argument(f + ": factor " + *key + " is not a case key (mushy keys)");
    if (*key == "run.seed" || *key == "run.name" || *key == "run.output_dir")
      throw std::invalid_argument(f + ": factor " + *key + ": the sweep sets it itself");
    if (!keys.insert(*key).second)
      throw std::invalid_argument(f + ": factor " + *key + " is given twice");
    SweepFactor factor{*key, {}, std::nullopt, {}};
    const std::string where = f + ": factor " + *key;
    if (levels) {
      if (optimise)
        throw std::invalid_argument(where +
                                    ": optimise searches a range = [lo, hi] (with unit), "
                                    "not levels");
      if (ft->get("count") || ft->get("unit") || ft->get("scale"))
        throw std::invalid_argument(where + ": count, unit and scale go with range, not levels");
      for (const auto& l : *levels) factor.levels.push_back(as_set_text(l, where));
    } else {
      const auto lo = range->size() == 2 ? (*range)[0].value<double>() : std::nullopt;
      const auto hi = range->size() == 2 ? (*range)[1].value<double>() : std::nullopt;
      if (!lo || !hi || !std::isfinite(*lo) || !std::isfinite(*hi) || !(*lo < *hi))
        throw std::invalid_argument(where + ": range must be two numbers [lo, hi] with lo < hi");
      factor.range = std::pair{*lo, *hi};
      if (const auto* u = ft->get("unit")) {
        const auto text = u->value<std::string>();
        if (!text) throw std::invalid_argument(where + ": unit must be a string (\"%\", \"deg\")");
        factor.unit = *text;
      }
      if (const auto* sc = ft->get("scale")) {
        const auto text = sc->value<std::string>();
        if (!text || (*text != "linear" && *text != "log"))
          throw std::invalid_argument(where + ": scale must be \"linear\" or \"log\"");
        factor.log_scale = *text == "log";
        if (factor.log_scale && !(*lo > 0))
          throw std::invalid_argument(where + ": scale = \"log\" needs a range above 0");
      }
      const auto* count = ft->get("count");
      if (optimise && count)
        throw std::invalid_argument(where +
                                    ": optimise chooses its own points; count is for "
                                    "one-factor and grid");
      if (!optimise) {
        const auto n = count ? count->value<int64_t>() : std::nullopt;
        if (!n || *n < 2 || *n > 1000)
          throw std::invalid_argument(where + ": a range in a " + s.strategy +
                                      " sweep needs count = <levels> (an integer in [2, 1000])");
        for (int64_t i = 0; i < *n; ++i)
          factor.levels.push_back(factor.level_at(
              factor.value_at(-1 + 2 * static_cast<double>(i) / static_cast<double>(*n - 1))));
      }
    }
    s.factors.push_back(factor);
  }
  return s;
}

}  // namespace mushy::batch
