// The choices of `mushy sweep`: the objective, the Pareto front, the grid, and the sweep file's
// checks. (Its end-to-end runs are in tests/e2e/sweep_test.cc.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "orchestrator/batch/surface_optimiser.h"
#include "orchestrator/batch/sweep_analysis.h"
#include "orchestrator/batch/sweep_spec.h"
#include "support/case.h"

namespace mushy::batch {
namespace {

ConditionStats cond(double c, double ac) {
  ConditionStats s;
  s.runs = s.completed = 3;
  s.crop_loss = c;
  s.cropped_alignment = ac;
  return s;
}

TEST(SweepObjective, LeastCropLossThatReachesTheAlignmentBound) {
  const std::vector<ConditionStats> s = {cond(0.10, 0.95), cond(0.05, 0.85), cond(0.08, 0.92),
                                         cond(0.05, 0.90)};
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  // Without a bound: least C, equal C going to the better aligned.
  EXPECT_EQ(*choose_best(s, all, std::nullopt).index, 3u);
  const Choice bounded = choose_best(s, all, 0.91);
  EXPECT_EQ(*bounded.index, 2u);
  EXPECT_TRUE(bounded.meets_bound);
  // Nothing reaches 0.99: the closest, flagged.
  const Choice none = choose_best(s, all, 0.99);
  EXPECT_EQ(*none.index, 0u);
  EXPECT_FALSE(none.meets_bound);
  // Among a stage's candidates only.
  EXPECT_EQ(*choose_best(s, {0, 2}, std::nullopt).index, 2u);
  // A condition none of whose runs completed is never chosen.
  auto failed = s;
  failed[3].completed = 0;
  failed[3].crop_loss = failed[3].cropped_alignment = std::nan("");
  EXPECT_EQ(*choose_best(failed, all, std::nullopt).index, 1u);
}

TEST(SweepObjective, ParetoFrontIsTheUndominatedConditionsInOrderOfLoss) {
  const std::vector<ConditionStats> s = {cond(0.10, 0.95), cond(0.05, 0.85), cond(0.08, 0.92),
                                         cond(0.09, 0.91), cond(0.05, 0.80)};
  // 3 is beaten by 2 (less C, more A); 4 by 1 (same C, more A).
  EXPECT_EQ(pareto_front(s), (std::vector<std::size_t>{1, 2, 0}));
}

TEST(SweepGrid, EveryCombinationFirstFactorSlowest) {
  const auto g = grid_conditions({{"a", {"1", "2"}, {}, {}}, {"b", {"x", "y", "z"}, {}, {}}});
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(describe(g[0]), "a=1, b=x");
  EXPECT_EQ(describe(g[5]), "a=2, b=z");
  EXPECT_EQ(describe({}), "the case as it is");
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto p =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(getpid()) + ".toml");
  std::ofstream(p) << text;
  return p;
}

const std::string kCase = std::string(MUSHY_SOURCE_DIR) + "/cases/tests/small_capsule.toml";

TEST(SweepSpecFile, ReadsTheThesisLayout) {
  const auto p = write("sweep_ok", "case = \"" + kCase +
                                       "\"\nseeds = 5\nstrategy = \"grid\"\n[objective]\n"
                                       "min_cropped_alignment = 0.9\n[set]\n\"grains.count\" = "
                                       "30\n[[factors]]\nkey = \"fem.die_angle\"\nlevels = "
                                       "[\"-1 deg\", \"0 deg\"]\n[[factors]]\nkey = "
                                       "\"grains.aspect_ratio\"\nlevels = [1.5, 2]\n");
  const SweepSpec s = read_sweep_spec(p);
  EXPECT_EQ(s.seeds, 5u);
  EXPECT_EQ(s.strategy, "grid");
  EXPECT_DOUBLE_EQ(*s.min_cropped_alignment, 0.9);
  EXPECT_EQ(s.sets, (std::vector<std::string>{"grains.count=30"}));
  ASSERT_EQ(s.factors.size(), 2u);
  EXPECT_EQ(s.factors[0].levels, (std::vector<std::string>{"-1 deg", "0 deg"}));
  EXPECT_EQ(s.factors[1].levels, (std::vector<std::string>{"1.5", "2"}));
  std::filesystem::remove(p);
}

TEST(SweepSpecFile, BadEntriesNameWhatIsWrongAndWhatIsAllowed) {
  const std::string head = "case = \"" + kCase + "\"\n";
  const std::string factor = "[[factors]]\nkey = \"grains.count\"\nlevels = [30]\n";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {factor, "case = \"<case file>\" is missing"},
      {"case = \"nowhere.toml\"\n" + factor, "does not exist"},
      {head + "strategy = \"random\"\n" + factor, "\"one-factor\""},
      {head + "seeds = 0\n" + factor, "seeds must be an integer in [1, 1000]"},
      {head, "no [[factors]]"},
      {head + "[[factors]]\nkey = \"grains.cout\"\nlevels = [1]\n", "not a case key"},
      {head + "[[factors]]\nkey = \"run.seed\"\nlevels = [1]\n", "the sweep sets it itself"},
      {head + "[objective]\nmin_alignment = 0.9\n" + factor, "allowed: min_cropped_alignment"},
      {head + "colour = 1\n" + factor, "unknown entry 'colour'"},
      {head + factor + factor, "given twice"},
      {head + "strategy = \"optimise\"\n" + factor, "optimise searches a range"},
      {head + "[[factors]]\nkey = \"fem.die_angle\"\nrange = [0, 5]\nunit = \"deg\"\n",
       "needs count = <levels>"},
      {head + "strategy = \"optimise\"\n[[factors]]\nkey = \"fem.die_angle\"\nrange = [5, 0]\n",
       "lo < hi"},
      {head + "strategy = \"optimise\"\n[[factors]]\nkey = \"fem.die_angle\"\nrange = [0, 5]\n"
              "count = 3\n",
       "optimise chooses its own points"},
      {head + "[optimise]\nbudget = 20\n" + factor, "[optimise] is for strategy"},
      {head + "strategy = \"optimise\"\n[optimise]\nbudget = 1\n[[factors]]\nkey = "
              "\"fem.die_angle\"\nrange = [0, 5]\n",
       "budget (conditions"},
      {head + "[[factors]]\nkey = \"grains.count\"\nlevels = [30]\nsteps = 3\n",
       "allowed: key, levels, range, unit, count, scale"},
      {head + "[[factors]]\nkey = \"fem.die_angle\"\nrange = [-2, 5]\nscale = \"log\"\n"
              "count = 3\n",
       "needs a range above 0"},
  };
  for (const auto& [text, expected] : bad) {
    const auto p = write("sweep_bad", text);
    try {
      read_sweep_spec(p);
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
          << e.what() << "\nexpected: " << expected;
    }
    std::filesystem::remove(p);
  }
}

TEST(SweepSpecFile, ARangeGivesEqualStepsOrTheIntervalTheOptimiserSearches) {
  const auto p = write("sweep_range", "case = \"" + kCase +
                                          "\"\n[set]\n\"output.frames_at\" = [\"10 %\", \"20 "
                                          "%\"]\n[[factors]]\nkey = \"fem.capsule_volume_rate\"\n"
                                          "range = [20, 60]\nunit = \"%\"\ncount = 5\n");
  const SweepSpec s = read_sweep_spec(p);
  EXPECT_EQ(s.sets, (std::vector<std::string>{"output.frames_at=[10 %,20 %]"}));
  EXPECT_EQ(s.factors[0].levels,
            (std::vector<std::string>{"20 %", "30 %", "40 %", "50 %", "60 %"}));
  const auto q = write("sweep_optimise",
                       "case = \"" + kCase +
                           "\"\nstrategy = \"optimise\"\n[optimise]\nbudget = 12\n[[factors]]\n"
                           "key = \"fem.die_angle\"\nrange = [-2, 5]\nunit = \"deg\"\n");
  const SweepSpec o = read_sweep_spec(q);
  EXPECT_EQ(o.budget, 12u);
  EXPECT_TRUE(o.factors[0].levels.empty());
  EXPECT_EQ(o.factors[0].checked_levels(), (std::vector<std::string>{"-2 deg", "5 deg"}));
  EXPECT_EQ(o.factors[0].level_at(1.5), "1.5 deg");
  EXPECT_DOUBLE_EQ(o.factors[0].value_at(0), 1.5);
  // A log scale: equal ratios, the centre at the geometric mean.
  const auto r = write("sweep_log", "case = \"" + kCase +
                                        "\"\n[[factors]]\nkey = \"geometry.magnet_aspect_ratio\"\n"
                                        "range = [0.25, 4]\nscale = \"log\"\ncount = 5\n");
  const SweepSpec l = read_sweep_spec(r);
  EXPECT_EQ(l.factors[0].levels, (std::vector<std::string>{"0.25", "0.5", "1", "2", "4"}));
  EXPECT_NEAR(l.factors[0].value_at(0), 1.0, 1e-15);
  EXPECT_NEAR(l.factors[0].spread_at(0, 0.5), 0.5 * (2 - 0.5), 1e-15);
  std::filesystem::remove(r);
  std::filesystem::remove(p);
  std::filesystem::remove(q);
}

// Every shipped sweep file reads, and each of its levels is a valid case.
TEST(SweepSpecFile, EveryShippedSweepReadsAndItsLevelsValidate) {
  int n = 0;
  for (const auto& f :
       std::filesystem::recursive_directory_iterator(std::string(MUSHY_SOURCE_DIR) + "/cases")) {
    if (f.path().stem().extension() != ".sweep") continue;
    ++n;
    SCOPED_TRACE(f.path().string());
    const SweepSpec s = read_sweep_spec(f.path());
    if (s.strategy == "optimise") {
      OptimiserSettings o;
      o.dimension = s.factors.size();
      o.budget = s.budget;
      EXPECT_NO_THROW(SurfaceOptimiser{o});
    }
    for (const auto& factor : s.factors)
      for (const auto& level : factor.checked_levels()) {
        auto sets = s.sets;
        sets.push_back(factor.key + "=" + level);
        EXPECT_NO_THROW(Case::load(s.case_file.string(), sets)) << factor.key << "=" << level;
      }
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace mushy::batch
