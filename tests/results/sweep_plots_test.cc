// The sweep plots of a synthetic one-factor sweep (2 factors of 5 and 4 levels, one condition
// that did not complete) and a 3 × 3 grid: both PNGs at their sizes, the chosen condition ringed
// at its point, seed-spread bars up to ± the spread and no further, the bound dashed at its A,
// the condition with NaN means left out, the grid's marginal means; and what the plots cannot
// do without named when missing.
#include "orchestrator/results/sweep_plots.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orchestrator/results/impl/plot_canvas.h"
#include "tests/results/png_read.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

constexpr double kNan = NAN;

SweepConditionRecord condition(std::vector<std::string> levels, std::size_t stage, double c,
                               double a) {
  SweepConditionRecord r;
  r.levels = std::move(levels);
  r.stage = stage;
  r.runs = 3;
  r.completed = std::isfinite(c) ? 3 : 0;
  r.crop_loss = c;
  r.crop_loss_spread = std::isfinite(c) ? 0.004 : kNan;
  r.cropped_alignment = a;
  r.cropped_alignment_spread = std::isfinite(a) ? 0.01 : kNan;
  r.alignment = a + 0.02;
  r.peak_die_load = 1e5;
  return r;
}

// The conditions no other beats in both C (less) and cropped A (more).
void mark_pareto(SweepData& d) {
  for (auto& a : d.conditions) {
    if (!std::isfinite(a.crop_loss)) continue;
    a.pareto = true;
    for (const auto& b : d.conditions) {
      if (b.crop_loss <= a.crop_loss && b.cropped_alignment >= a.cropped_alignment &&
          (b.crop_loss < a.crop_loss || b.cropped_alignment > a.cropped_alignment)) {
        a.pareto = false;
      }
    }
  }
}

// Stage 1 over the capsule's volume rate keeps 40 %; stage 2 over the die angle at 40 % chooses
// 1 deg (the least C whose cropped A reaches 0.9); 2 deg did not complete.
SweepData one_factor_sweep() {
  SweepData d;
  d.sweep_file = "cases/chapter3/thesis_study.sweep.toml";
  d.strategy = "one-factor";
  d.factors = {"fem.capsule_volume_rate", "fem.die_angle"};
  d.min_cropped_alignment = 0.9;
  const char* rates[] = {"20 %", "30 %", "40 %", "50 %", "60 %"};
  const double c0[] = {0.10, 0.08, 0.07, 0.075, 0.09}, a0[] = {0.86, 0.89, 0.91, 0.93, 0.94};
  for (int j = 0; j < 5; ++j) d.conditions.push_back(condition({rates[j], ""}, 0, c0[j], a0[j]));
  const char* angles[] = {"-1 deg", "0 deg", "1 deg", "2 deg"};
  const double c1[] = {0.085, 0.072, 0.06, kNan}, a1[] = {0.90, 0.905, 0.92, kNan};
  for (int j = 0; j < 4; ++j)
    d.conditions.push_back(condition({"40 %", angles[j]}, 1, c1[j], a1[j]));
  d.best = 7;
  mark_pareto(d);
  return d;
}

// 3 × 3 levels: C = base of factor 0's level + offset of factor 1's, so each factor-0 level's
// marginal mean is its middle condition's value.
SweepData grid_sweep() {
  SweepData d;
  d.sweep_file = "grid.sweep.toml";
  d.strategy = "grid";
  d.factors = {"fem.capsule_volume_rate", "grains.count"};
  const char* rates[] = {"20 %", "40 %", "60 %"};
  const char* counts[] = {"small", "medium", "large"};  // no numbers: categories
  const double base[] = {0.10, 0.07, 0.09}, offset[] = {-0.01, 0, 0.01};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      d.conditions.push_back(
          condition({rates[i], counts[j]}, 0, base[i] + offset[j], 0.88 + 0.02 * i + 0.01 * j));
    }
  }
  d.best = 3;  // 40 %, small
  mark_pareto(d);
  return d;
}

class SweepPlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("sweep_plots");
    written_ = write_sweep_plots(d_, dir_ / "plots");
    axes_ = internal::sweep_factor_axes(d_);
  }
  SweepData d_ = one_factor_sweep();
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> written_;
  std::vector<internal::SweepFactorAxes> axes_;
};

TEST_F(SweepPlotsTest, WritesBothPlotsAtTheirSizes) {
  ASSERT_EQ(written_.size(), 2u);
  EXPECT_EQ(written_[0], dir_ / "plots" / "sweep_factors.png");
  EXPECT_EQ(written_[1], dir_ / "plots" / "sweep_pareto.png");
  const auto size = internal::sweep_factors_size(2);
  const Png factors(written_[0]);
  EXPECT_EQ(factors.width(), size.width);
  EXPECT_EQ(factors.height(), size.height);
  const Png pareto(written_[1]);
  EXPECT_EQ(pareto.width(), internal::kPlotWidth);
  EXPECT_EQ(pareto.height(), internal::kPlotHeight);
  EXPECT_EQ(internal::sweep_factors_size(3).width, 1200) << "three factors get room";
}

// Each stage's levels, at their leading numbers.
TEST_F(SweepPlotsTest, EachColumnHoldsItsStagesLevels) {
  ASSERT_EQ(axes_.size(), 2u);
  EXPECT_EQ(axes_[0].levels, (std::vector<std::string>{"20 %", "30 %", "40 %", "50 %", "60 %"}));
  EXPECT_EQ(axes_[0].positions, (std::vector<double>{20, 30, 40, 50, 60}));
  EXPECT_EQ(axes_[1].positions, (std::vector<double>{-1, 0, 1, 2}));
  EXPECT_LT(axes_[0].crop_loss.right, axes_[1].crop_loss.left) << "side by side";
  EXPECT_LT(axes_[0].crop_loss.bottom, axes_[0].alignment.top) << "C above A";
  // The C axes hold every mean ± spread in % (6 − 0.4 .. 10 + 0.4), A the bound too.
  EXPECT_LT(axes_[0].crop_loss.y_lo, 5.6);
  EXPECT_GT(axes_[0].crop_loss.y_hi, 10.4);
  EXPECT_LT(axes_[1].alignment.y_lo, 0.85);
  EXPECT_GT(axes_[1].alignment.y_hi, 0.95);
}

TEST_F(SweepPlotsTest, ChosenConditionIsRingedAtItsPoints) {
  const Png png(written_[0]);
  const Rgb ring = internal::kSweepChosenColour;
  const auto& die = axes_[1];
  EXPECT_GT(png.near(ring, 40, die.crop_loss.px(1), die.crop_loss.py(6.0), 12), 30);
  EXPECT_GT(png.near(ring, 40, die.alignment.px(1), die.alignment.py(0.92), 12), 30);
  // Not at another condition's point.
  EXPECT_EQ(png.near(ring, 40, die.crop_loss.px(0), die.crop_loss.py(7.2), 12), 0);
  EXPECT_EQ(png.near(ring, 40, axes_[0].crop_loss.px(40), axes_[0].crop_loss.py(7.0), 12), 0);

  const Png pareto(written_[1]);
  const auto p = internal::sweep_pareto_axes(d_);
  EXPECT_GT(pareto.near(ring, 40, p.px(6.0), p.py(0.92), 14), 40);
  EXPECT_EQ(pareto.near(ring, 40, p.px(7.5), p.py(0.93), 14), 0);
}

// 20 %: C = 10 ± 0.4 %, A = 0.86 ± 0.01. The bar's colour above and below the marker up to the
// spread, none beyond its cap.
TEST_F(SweepPlotsTest, SeedSpreadBarsReachThePlusMinusSpread) {
  const Png png(written_[0]);
  const Rgb colour = internal::sweep_factor_colour(0);
  auto expect_bar = [&](const internal::SweepAxes& a, double v, double sd) {
    const double x = a.px(20), top = a.py(v + sd), bottom = a.py(v - sd), y = a.py(v);
    ASSERT_GT(bottom - top, 24) << "a bar long enough to test";
    EXPECT_GE(png.count(colour, 60, x - 1, top + 1, x + 2, y - 6), static_cast<int>(y - top - 9));
    EXPECT_GE(png.count(colour, 60, x - 1, y + 6, x + 2, bottom - 1),
              static_cast<int>(bottom - y - 9));
    EXPECT_EQ(png.count(colour, 60, x - 1, top - 12, x + 2, top - 3), 0) << "above the cap";
  };
  expect_bar(axes_[0].crop_loss, 10.0, 0.4);
  expect_bar(axes_[0].alignment, 0.86, 0.01);
  // The pareto plot's bars both ways at 20 % (C 10 %, A 0.86), at 0.8 of the spread (lighter:
  // drawn at 70 % opacity).
  const Png pareto(written_[1]);
  const auto p = internal::sweep_pareto_axes(d_);
  const double x = p.px(10), y = p.py(0.86);
  for (double dc : {-0.32, 0.32}) {
    EXPECT_GE(pareto.count(colour, 90, p.px(10 + dc) - 1, y - 2, p.px(10 + dc) + 2, y + 3), 3)
        << dc;
  }
  for (double da : {-0.008, 0.008}) {
    EXPECT_GE(pareto.count(colour, 90, x - 2, p.py(0.86 + da) - 1, x + 3, p.py(0.86 + da) + 2), 3)
        << da;
  }
  EXPECT_EQ(pareto.count(colour, 90, x - 2, p.py(0.872) - 4, x + 3, p.py(0.872)), 0) << "above";
}

TEST_F(SweepPlotsTest, BoundIsDashedAtItsAlignment) {
  const Png png(written_[0]);
  const Rgb bound = internal::kSweepBoundColour;
  for (const auto& f : axes_) {
    const auto& a = f.alignment;
    const double y = a.py(0.9), w = a.right - a.left;
    const int on = png.count(bound, 40, a.left + 2, y - 1, a.right - 2, y + 2);
    EXPECT_GT(on, 0.4 * w) << "dashes along the panel";
    EXPECT_LT(on, 2.4 * w) << "dashed, not solid over three rows";
    EXPECT_EQ(png.count(bound, 40, a.left + 2, y + 6, a.right - 2, y + 12), 0) << "only there";
    EXPECT_EQ(png.count(bound, 40, f.crop_loss.left, f.crop_loss.top, f.crop_loss.right,
                        f.crop_loss.bottom),
              0)
        << "not on the C panels";
  }
  const Png pareto(written_[1]);
  const auto p = internal::sweep_pareto_axes(d_);
  EXPECT_GT(pareto.count(bound, 40, p.left + 2, p.py(0.9) - 1, p.right - 2, p.py(0.9) + 2),
            0.4 * (p.right - p.left));
}

// 2 deg did not complete: its tick stays, its column of the panel has no mark of the stage.
TEST_F(SweepPlotsTest, ConditionWithoutCompletedRunsIsLeftOut) {
  const Png png(written_[0]);
  const Rgb colour = internal::sweep_factor_colour(1);
  for (const auto* a : {&axes_[1].crop_loss, &axes_[1].alignment}) {
    // Tolerance 30: the bound's antialiased red lies within 60 of the orange.
    EXPECT_EQ(png.count(colour, 30, a->px(2) - 5, a->top + 2, a->px(2) + 6, a->bottom - 2), 0);
    EXPECT_GT(
        png.near(colour, 30, a->px(0), a == &axes_[1].crop_loss ? a->py(7.2) : a->py(0.905), 3),
        10);
  }
}

TEST(SweepPlots, GridDrawsMarginalMeansOverEachCondition) {
  const SweepData d = grid_sweep();
  const auto dir = scratch_dir("sweep_plots_grid");
  const auto written = write_sweep_plots(d, dir);
  ASSERT_EQ(written.size(), 2u);
  const auto axes = internal::sweep_factor_axes(d);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_EQ(axes[1].positions, (std::vector<double>{0, 1, 2})) << "categories";
  EXPECT_EQ(axes[1].levels, (std::vector<std::string>{"small", "medium", "large"}));
  const Png png(written[0]);
  const Rgb grey{0.66, 0.66, 0.66};
  const auto& rate = axes[0].crop_loss;
  // 60 %: the marginal mean 9 % (the factor's colour), the conditions at 8 and 10 % in grey.
  EXPECT_GT(png.near(internal::sweep_factor_colour(0), 20, rate.px(60), rate.py(9), 2), 15);
  EXPECT_GT(png.near(grey, 20, rate.px(60), rate.py(10), 2), 15);
  EXPECT_GT(png.near(grey, 20, rate.px(60), rate.py(8), 2), 15);
  // Factor 1 "large": the mean of 9, 8 and 10 % (+1 each) is 9.67 %.
  const auto& count = axes[1].crop_loss;
  EXPECT_GT(png.near(internal::sweep_factor_colour(1), 20, count.px(2), count.py(29.0 / 3), 2), 15);
  // The chosen condition (40 %, small: C 6 %) ringed in both columns.
  EXPECT_GT(png.near(internal::kSweepChosenColour, 40, rate.px(40), rate.py(6), 12), 30);
  EXPECT_GT(png.near(internal::kSweepChosenColour, 40, count.px(0), count.py(6), 12), 30);
  const Png pareto(written[1]);
  EXPECT_EQ(pareto.width(), internal::kPlotWidth);
}

// The thesis's three stages (5, 8 and 3 levels): the columns side by side inside the image, each
// level's mean in its stage's colour, and every panel's level ticks labelled.
TEST(SweepPlots, ThreeFactorsOfUpToEightLevelsSideBySide) {
  SweepData d;
  d.sweep_file = "thesis_study.sweep.toml";
  d.strategy = "one-factor";
  d.factors = {"fem.capsule_volume_rate", "fem.die_angle", "geometry.magnet_height"};
  d.min_cropped_alignment = 0.9;
  const std::vector<std::vector<std::string>> levels{
      {"20 %", "30 %", "40 %", "50 %", "60 %"},
      {"-2 deg", "-1 deg", "0 deg", "1 deg", "2 deg", "3 deg", "4 deg", "5 deg"},
      {"2 mm", "4 mm", "6 mm"}};
  const std::vector<std::string> chosen{"40 %", "2 deg", ""};
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t j = 0; j < levels[k].size(); ++j) {
      std::vector<std::string> l(3);
      for (std::size_t i = 0; i < k; ++i) l[i] = chosen[i];
      l[k] = levels[k][j];
      const double t = static_cast<double>(j) / static_cast<double>(levels[k].size() - 1);
      d.conditions.push_back(condition(l, k, 0.09 - 0.01 * k + 0.02 * (t - 0.5) * (t - 0.5),
                                       0.87 + 0.02 * k + 0.05 * t));
    }
  }
  d.best = 13 + 1;  // 40 %, 2 deg, 4 mm
  mark_pareto(d);
  const auto dir = scratch_dir("sweep_plots_three");
  const auto written = write_sweep_plots(d, dir);
  const auto size = internal::sweep_factors_size(3);
  const Png png(written[0]);
  ASSERT_EQ(png.width(), size.width);
  const auto axes = internal::sweep_factor_axes(d);
  ASSERT_EQ(axes.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    const auto& c = axes[k].crop_loss;
    EXPECT_GT(c.left, k == 0 ? 80.0 : axes[k - 1].crop_loss.right + 20);
    EXPECT_LT(c.right, size.width - 20);
    EXPECT_GT(c.right - c.left, 300) << "room for 8 level labels";
    EXPECT_EQ(axes[k].levels, levels[k]);
    const auto& a = axes[k].alignment;
    for (std::size_t j = 0; j < levels[k].size(); ++j) {
      const auto& r = d.conditions[(k == 0 ? 0 : k == 1 ? 5 : 13) + j];
      EXPECT_GT(png.near(internal::sweep_factor_colour(k), 20, c.px(axes[k].positions[j]),
                         c.py(100 * r.crop_loss), 2),
                15)
          << j;
      // A label under every tick: dark text pixels below the A panel.
      EXPECT_GT(png.count({0, 0, 0}, 80, a.px(axes[k].positions[j]) - 12, a.bottom + 8,
                          a.px(axes[k].positions[j]) + 13, a.bottom + 40),
                10)
          << j;
    }
  }
}

TEST(SweepPlots, MissingDataIsNamed) {
  const auto dir = scratch_dir("sweep_plots_missing");
  auto expect_error = [&](const SweepData& d, const std::string& needle) {
    try {
      write_sweep_plots(d, dir);
      ADD_FAILURE() << "no error; expected one naming " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "sweep_factors.png")) << needle;
  };
  SweepData no_factors = one_factor_sweep();
  no_factors.factors.clear();
  expect_error(no_factors, "SweepData::factors is empty");

  SweepData no_conditions = one_factor_sweep();
  no_conditions.conditions.clear();
  expect_error(no_conditions, "SweepData::conditions is empty");

  SweepData short_levels = one_factor_sweep();
  short_levels.conditions[3].levels.pop_back();
  expect_error(short_levels,
               "condition 3 has 1 levels (SweepConditionRecord::levels), "
               "SweepData::factors has 2");

  SweepData bad_stage = one_factor_sweep();
  bad_stage.conditions[5].stage = 2;
  expect_error(bad_stage, "condition 5 is of stage 2");

  SweepData bad_best = one_factor_sweep();
  bad_best.best = 9;
  expect_error(bad_best, "SweepData::best) is 9, but SweepData::conditions has 9");
}

// No condition completed: both plots are written, empty, saying so.
TEST(SweepPlots, NothingCompletedStillWritesBothPlots) {
  SweepData d = one_factor_sweep();
  for (auto& c : d.conditions) c = condition(c.levels, c.stage, kNan, kNan);
  d.best.reset();
  const auto written = write_sweep_plots(d, scratch_dir("sweep_plots_none"));
  ASSERT_EQ(written.size(), 2u);
  for (const auto& p : written) EXPECT_TRUE(std::filesystem::exists(p)) << p;
}

}  // namespace
}  // namespace mushy::results::testing
