#include "orchestrator/batch/sweep_spec.h"

#include <toml++/toml.h>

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
  throw std::invalid_argument(where + ": a level is a string (\"50 %\"), a number or a boolean");
}

}  // namespace

SweepSpec read_sweep_spec(const std::filesystem::path& file) {
  const std::string f = file.string();
  toml::table t;
  try {
    t = toml::parse_file(f);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(f + ":" + std::to_string(e.source().begin.line) + ": " +
                                std::string(e.description()));
  }
  static const std::set<std::string> known = {"case",      "seeds", "strategy",
                                              "objective", "set",   "factors"};
  for (const auto& [k, v] : t)
    if (!known.count(std::string(k.str())))
      throw std::invalid_argument(f + ": unknown entry '" + std::string(k.str()) +
                                  "' (allowed: case, seeds, strategy, [objective], [set], "
                                  "[[factors]])");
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
    if (!v || (*v != "one-factor" && *v != "grid"))
      throw std::invalid_argument(f +
                                  ": strategy must be \"one-factor\" (the thesis's: each "
                                  "factor's best level before the next) or \"grid\" (full "
                                  "factorial)");
    s.strategy = *v;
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
    if (!key || !levels || levels->empty())
      throw std::invalid_argument(f +
                                  ": each [[factors]] needs key = \"<case key>\" and "
                                  "levels = [...] (at least one)");
    if (!find_key_spec(*key))
      throw std::invalid_argument(f + ": factor " + *key + " is not a case key (mushy keys)");
    if (*key == "run.seed" || *key == "run.name" || *key == "run.output_dir")
      throw std::invalid_argument(f + ": factor " + *key + ": the sweep sets it itself");
    if (!keys.insert(*key).second)
      throw std::invalid_argument(f + ": factor " + *key + " is given twice");
    SweepFactor factor{*key, {}};
    for (const auto& l : *levels) factor.levels.push_back(as_set_text(l, f + ": " + *key));
    s.factors.push_back(factor);
  }
  return s;
}

}  // namespace mushy::batch
