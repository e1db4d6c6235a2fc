// The study plots of a synthetic study (2 knobs × 3 levels, one a reference with no error, one
// level that did not complete): both PNGs at the plots' size, each knob's colour where its
// points are, the seed-spread band below the spread and not above it, a legend; and the study
// data the plots cannot do without named when missing.
#include "orchestrator/results/study_plots.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orchestrator/results/impl/plot_canvas.h"
#include "tests/results/png_read.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

void expect_colour(Pixel p, Rgb c) {
  EXPECT_NEAR(p.r, 255.0 * c.r, 1.5);
  EXPECT_NEAR(p.g, 255.0 * c.g, 1.5);
  EXPECT_NEAR(p.b, 255.0 * c.b, 1.5);
}

// The band's colour over white.
Rgb over_white(Rgb c, double alpha) {
  return {1 - alpha + alpha * c.r, 1 - alpha + alpha * c.g, 1 - alpha + alpha * c.b};
}

constexpr double kNan = NAN;

struct LevelSpec {
  std::string level;
  double cpu, curve_error, end_error, spread;
  bool reference;
};

// A rises from 0.63 and flattens; each level sits `curve_error` above the true curve.
StudyData synthetic_study() {
  StudyData d;
  d.case_name = "thesis_2d";
  for (int i = 0; i <= 10; ++i) d.reductions.push_back(0.05 * i);
  auto curve = [&](double offset) {
    std::vector<double> a;
    for (double r : d.reductions) a.push_back(0.63 + 0.3 * (1 - std::exp(-r / 0.12)) + offset);
    return a;
  };
  // The base case as it is: in StudyData::levels but no knob's.
  StudyLevel base;
  base.cpu_time = 100;
  base.observables.push_back({"alignment", "", curve(0.01), {0.94}, 0.002, 0.002, 0.01, 0.01});
  d.levels.push_back(base);

  auto add_knob = [&](const std::string& key, const std::string& reference,
                      const std::vector<LevelSpec>& specs) {
    StudyKnob k;
    k.key = key;
    k.reference = reference;
    for (const auto& s : specs) {
      StudyLevel l;
      l.knob = key;
      l.level = s.level;
      l.value = std::stod(s.level);
      l.reference = s.reference;
      l.runs = 3;
      l.completed = std::isfinite(s.curve_error) ? 3 : 0;
      l.cpu_time = s.cpu;
      l.wall_time = s.cpu / 2;
      ObservableStats a{"alignment", "",       curve(s.curve_error), {0.93 + s.end_error},
                        s.spread,    s.spread, s.curve_error,        s.end_error};
      if (!std::isfinite(s.curve_error)) a.curve_mean.assign(d.reductions.size(), kNan);
      l.observables.push_back({"crop_loss", "", {}, {0.1}, 0, 0, 0, 0});
      l.observables.push_back(a);
      k.levels.push_back(d.levels.size());
      d.levels.push_back(l);
    }
    k.reference_values.push_back({"alignment", "", curve(0), {0.93}, 0, 0, 0, 0});
    d.knobs.push_back(k);
  };
  add_knob("time.mass_scaling", "level 1e5 (most accurate)",
           {{"1e7", 20, 0.05, 0.03, 0.004, false},
            {"1e6", 60, 0.01, 0.006, 0.003, false},
            {"1e5", 200, 0, 0, 0.003, true}});
  // The middle level did not complete: no error, no spread.
  add_knob("dem.timestep_factor", "Richardson extrapolation from 0.5, 0.3, 0.1",
           {{"0.5", 800, 0.02, 0.012, 0.001, false},
            {"0.3", 1500, kNan, kNan, kNan, false},
            {"0.1", 4000, 0.002, 0.0015, 0.0015, false}});
  return d;
}

// The canvas study_error.png draws on, for its pixel coordinates (log10 units).
internal::PlotCanvas error_canvas(const StudyData& d) {
  const auto axes = internal::study_error_axes(d);
  internal::PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  c.set_range({axes.x_lo, axes.x_hi}, {axes.y_lo, axes.y_hi});
  return c;
}

// Near-black pixels (text) strictly inside the axes box: only a legend puts any there.
int text_pixels(const Png& png, const internal::PlotCanvas& c) {
  return png.count({0, 0, 0}, 60, c.left() + 3, c.top() + 3, c.right() - 3, c.bottom() - 3);
}

class StudyPlotsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("study_plots");
    written_ = write_study_plots(d_, dir_ / "plots");
  }
  StudyData d_ = synthetic_study();
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> written_;
};

TEST_F(StudyPlotsTest, WritesBothPlotsAtThePlotsSize) {
  ASSERT_EQ(written_.size(), 2u);
  EXPECT_EQ(written_[0], dir_ / "plots" / "study_error.png");
  EXPECT_EQ(written_[1], dir_ / "plots" / "study_alignment.png");
  for (const auto& p : written_) {
    SCOPED_TRACE(p.string());
    ASSERT_TRUE(std::filesystem::exists(p));
    EXPECT_GT(std::filesystem::file_size(p), 10000u);
    const Png png(p);
    EXPECT_EQ(png.width(), internal::kPlotWidth);
    EXPECT_EQ(png.height(), internal::kPlotHeight);
    expect_colour(png.at(3, 3), {1, 1, 1});
  }
}

// The axes hold every error, spread and CPU time that a log axis can show, with 8 % of room
// and no more (the legend fits in the top right here, so it does not widen the y range).
TEST_F(StudyPlotsTest, ErrorAxesHoldThePlottableValues) {
  const auto a = internal::study_error_axes(d_);
  EXPECT_LT(a.x_lo, std::log10(20.0));
  EXPECT_GT(a.x_hi, std::log10(4000.0));
  EXPECT_NEAR(a.x_hi - a.x_lo, 1.16 * std::log10(4000.0 / 20.0), 1e-9);
  EXPECT_LT(a.y_lo, std::log10(0.001));
  EXPECT_GT(a.y_hi, std::log10(0.05));
  EXPECT_NEAR(a.y_hi - a.y_lo, 1.16 * std::log10(0.05 / 0.001), 1e-9) << "zero and NaN left out";
}

TEST_F(StudyPlotsTest, ErrorPlotDrawsEachKnobAtItsLevels) {
  const Png png(written_[0]);
  const auto c = error_canvas(d_);
  // Each plotted level's marker centre carries its knob's colour.
  expect_colour(png.at(c.px(std::log10(20.0)), c.py(std::log10(0.05))),
                internal::study_knob_colour(0));
  expect_colour(png.at(c.px(std::log10(60.0)), c.py(std::log10(0.01))),
                internal::study_knob_colour(0));
  expect_colour(png.at(c.px(std::log10(800.0)), c.py(std::log10(0.02))),
                internal::study_knob_colour(1));
  // The level that did not complete is left out and the line joins its neighbours.
  const double mx = 0.5 * (std::log10(800.0) + std::log10(4000.0));
  const double my = 0.5 * (std::log10(0.02) + std::log10(0.002));
  EXPECT_GT(png.count(internal::study_knob_colour(1), 2, c.px(mx) - 2, c.py(my) - 4, c.px(mx) + 3,
                      c.py(my) + 5),
            3);
  // The reference level (error 0) is marked at its CPU time on the bottom of the axes.
  expect_colour(png.at(c.px(std::log10(200.0)), c.bottom() - 3), internal::study_knob_colour(0));
  EXPECT_GT(text_pixels(png, c), 300) << "a legend with text inside the axes";
}

// The seed spread of the reference level (0.003 at 200 s), just right of its marker: the band's
// colour below the spread, none of it above.
TEST_F(StudyPlotsTest, SeedSpreadBandReachesUpToTheSpread) {
  const Png png(written_[0]);
  const auto c = error_canvas(d_);
  const Rgb band = over_white(internal::study_knob_colour(0), internal::kStudyBandAlpha);
  const double x = c.px(std::log10(200.0)) + 5, y = c.py(std::log10(0.003));
  EXPECT_GE(png.count(band, 2, x, y + 3, x + 4, y + 40), 4 * 35) << "below the spread";
  EXPECT_EQ(png.count(band, 2, x, y - 40, x + 4, y - 2), 0) << "above the spread";
  // Far below, down to the bottom of the axes (clear of the reference mark).
  EXPECT_GE(png.count(band, 2, x, c.bottom() - 80, x + 4, c.bottom() - 20), 4 * 55);
}

TEST_F(StudyPlotsTest, AlignmentPlotOverlaysEveryLevelAndTheReferences) {
  const Png png(written_[1]);
  internal::PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  const int x0 = static_cast<int>(c.left()) + 2, y0 = static_cast<int>(c.top()) + 2;
  const int x1 = static_cast<int>(c.right()) - 2, y1 = static_cast<int>(c.bottom()) - 2;
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    // Knob 1's middle level has no curve and knob 0's most accurate one lies under the
    // reference: their shades show in the legend only.
    for (std::size_t j = 0; j < 3; ++j) {
      const bool legend_only = (k == 1 && j == 1) || (k == 0 && j == 2);
      EXPECT_GT(png.count(internal::study_level_colour(k, j, 3), 2, x0, y0, x1, y1),
                legend_only ? 40 : 150)
          << j;
    }
    EXPECT_GT(png.count(internal::study_reference_colour(k), 2, x0, y0, x1, y1), 300);
  }
  EXPECT_GT(text_pixels(png, c), 300) << "a legend with text inside the axes";
}

// Five knobs of five levels each: every knob's colour on the error plot, every level's shade on
// the alignment plot (its legend sample at least), and both legends inside the axes.
TEST(StudyPlots, FiveKnobsOfFiveLevelsStayInsideTheAxes) {
  StudyData d;
  d.case_name = "thesis_2d";
  for (int i = 0; i <= 10; ++i) d.reductions.push_back(0.05 * i);
  const char* keys[] = {"time.mass_scaling", "dem.timestep_factor", "dem.grain_count",
                        "fem.mesh_refinement", "coupling.tolerance"};
  const char* levels[] = {"1e7", "3e6", "1e6", "3e5", "1e5"};
  for (std::size_t k = 0; k < 5; ++k) {
    StudyKnob knob;
    knob.key = keys[k];
    const bool richardson = k % 2 == 1;
    knob.reference =
        richardson ? "Richardson extrapolation from 1e6, 3e5, 1e5" : "level 1e5 (most accurate)";
    for (std::size_t j = 0; j < 5; ++j) {
      StudyLevel l;
      l.knob = keys[k];
      l.level = levels[j];
      l.reference = !richardson && j == 4;
      l.cpu_time =
          10.0 * std::pow(2.2, static_cast<double>(j)) * (1 + 0.6 * static_cast<double>(k));
      const double error =
          l.reference ? 0 : 0.08 * std::pow(0.35, static_cast<double>(j)) * (1 + 0.3 * k);
      ObservableStats a{"alignment",           "",    {},    {0.93 + error},
                        0.002 * (1 + 0.2 * k), 0.002, error, 0.7 * error};
      for (double r : d.reductions)
        a.curve_mean.push_back(0.63 + 0.3 * (1 - std::exp(-r / 0.12)) + error);
      l.observables.push_back(a);
      knob.levels.push_back(d.levels.size());
      d.levels.push_back(l);
    }
    ObservableStats ref = d.levels[knob.levels.back()].observables[0];
    knob.reference_values.push_back(ref);
    d.knobs.push_back(knob);
  }
  const auto dir = scratch_dir("study_plots_many");
  const auto written = write_study_plots(d, dir);
  ASSERT_EQ(written.size(), 2u);
  const internal::PlotCanvas c(internal::kPlotWidth, internal::kPlotHeight, {});
  auto expect_inside_axes = [&](const Png& png) {
    // Right of the axes, between its top and bottom, nothing is drawn.
    EXPECT_EQ(png.count({1, 1, 1}, 0, c.right() + 2, c.top(), png.width(), c.bottom()),
              static_cast<int>((png.width() - c.right() - 2) * (c.bottom() - c.top())));
    EXPECT_GT(text_pixels(png, c), 1000) << "a legend of five knobs";
  };
  const Png error(written[0]);
  expect_inside_axes(error);
  const Png alignment(written[1]);
  expect_inside_axes(alignment);
  for (std::size_t k = 0; k < 5; ++k) {
    SCOPED_TRACE(k);
    EXPECT_GT(
        error.count(internal::study_knob_colour(k), 2, c.left(), c.top(), c.right(), c.bottom()),
        100);
    for (std::size_t j = 0; j < 5; ++j) {
      EXPECT_GT(alignment.count(internal::study_level_colour(k, j, 5), 2, c.left(), c.top(),
                                c.right(), c.bottom()),
                20)
          << j;
    }
  }
}

// A knob of its reference level alone, that cost no measured time: nothing a log axis can show,
// yet both plots are written (empty axes, the curve and its legend on the other).
TEST(StudyPlots, NothingToShowOnALogAxisStillWritesBothPlots) {
  StudyData d;
  d.case_name = "tiny";
  d.reductions = {0, 0.05, 0.1};
  StudyLevel l;
  l.knob = "time.mass_scaling";
  l.level = "1e5";
  l.reference = true;
  l.observables.push_back({"alignment", "", {0.63, 0.7, kNan}, {0.7}, kNan, kNan, 0, 0});
  d.levels.push_back(l);
  d.knobs.push_back({"time.mass_scaling",
                     "level 1e5 (most accurate)",
                     kNan,
                     {0},
                     {{"alignment", "", {0.63, 0.7, kNan}, {0.7}, 0, 0, 0, 0}}});
  const auto dir = scratch_dir("study_plots_tiny");
  const auto written = write_study_plots(d, dir);
  ASSERT_EQ(written.size(), 2u);
  for (const auto& p : written) {
    const Png png(p);
    EXPECT_EQ(png.width(), internal::kPlotWidth) << p;
  }
  const auto a = internal::study_error_axes(d);
  EXPECT_EQ(a.x_lo, 0);
  EXPECT_EQ(a.x_hi, 1);
}

TEST(StudyPlots, MissingDataIsNamed) {
  const auto dir = scratch_dir("study_plots_missing");
  auto expect_error = [&](const StudyData& d, const std::string& needle) {
    try {
      write_study_plots(d, dir);
      ADD_FAILURE() << "no error; expected one naming " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "study_error.png")) << needle;
  };
  expect_error(StudyData{}, "StudyData::levels is empty");

  StudyData no_knobs = synthetic_study();
  no_knobs.knobs.clear();
  expect_error(no_knobs, "StudyData::knobs is empty");

  StudyData no_alignment = synthetic_study();
  auto& obs = no_alignment.levels[2].observables;
  obs.erase(obs.begin() + 1);
  expect_error(no_alignment,
               "level \"time.mass_scaling = 1e6\" has no observable \"alignment\" (it has "
               "\"crop_loss\")");

  StudyData no_reference = synthetic_study();
  no_reference.knobs[1].reference_values[0].name = "crop_loss";
  expect_error(no_reference, "the reference of knob \"dem.timestep_factor\"");

  StudyData bad_index = synthetic_study();
  bad_index.knobs[0].levels.push_back(42);
  expect_error(bad_index, "knob \"time.mass_scaling\" names level 42");

  StudyData short_curve = synthetic_study();
  short_curve.levels[1].observables[1].curve_mean.pop_back();
  expect_error(short_curve, "the alignment curve has 10 points, StudyData::reductions has 11");
}

}  // namespace
}  // namespace mushy::results::testing
