// sweep_surface.png: the optimise sweep's fitted surfaces through the optimum, read back with an
// independent PNG reader: one column per factor, the optimum's error bars at its value, the
// shaded standard error, and no plot without an optimum.
#include "orchestrator/results/sweep_surface_plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "orchestrator/results/sweep_plots.h"
#include "tests/results/png_read.h"

namespace mushy::results {
namespace {

namespace fs = std::filesystem;
using testing::Png;

SweepData optimised() {
  SweepData d;
  d.sweep_file = "joint.sweep.toml";
  d.strategy = "optimise";
  d.factors = {"fem.capsule_volume_rate", "fem.die_angle"};
  d.min_cropped_alignment = 0.9;
  for (double z : {20.0, 40.0, 60.0}) {
    SweepConditionRecord r;
    r.levels = {std::to_string(z) + " %", "1 deg"};
    r.runs = r.completed = 3;
    r.crop_loss = 0.1 + 1e-5 * (z - 35) * (z - 35);
    r.cropped_alignment = 0.92;
    d.conditions.push_back(r);
  }
  SweepOptimum o;
  o.values = {35, 1};
  o.spreads = {4, 0.5};
  o.units = {"%", "deg"};
  o.crop_loss = 0.1;
  o.crop_loss_se = 0.005;
  o.cropped_alignment = 0.92;
  o.cropped_alignment_se = 0.01;
  o.ranges = {{20, 60}, {-2, 5}};
  for (std::size_t k = 0; k < 2; ++k) {
    SweepProfile p;
    const auto [lo, hi] = o.ranges[k];
    for (int i = 0; i <= 50; ++i) {
      const double x = lo + (hi - lo) * i / 50.0, u = (x - o.values[k]) / (hi - lo);
      p.value.push_back(x);
      p.crop_loss.push_back(0.1 + 0.1 * u * u);
      p.crop_loss_se.push_back(0.005);
      p.cropped_alignment.push_back(0.92 - 0.02 * u);
      p.cropped_alignment_se.push_back(0.01);
    }
    o.profiles.push_back(p);
  }
  d.optimum = o;
  return d;
}

TEST(SweepSurfacePlot, DrawsEachFactorsSurfaceWithTheOptimumAtItsValue) {
  const fs::path dir = fs::temp_directory_path() / ("surface_plot_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto written = write_sweep_surface_plot(optimised(), dir);
  ASSERT_TRUE(written);
  const Png png(*written);
  // A column of 380 px per factor, 70 px apart (room for the tick labels), 90 px left and 30 px
  // right margins.
  EXPECT_EQ(png.width(), 90 + 2 * 380 + 70 + 30);
  const Rgb ring = internal::kSweepChosenColour;
  for (int k = 0; k < 2; ++k) {
    const double left = 90 + k * 450.0;
    const double lo = k == 0 ? 20 : -2, hi = k == 0 ? 60 : 5, x = k == 0 ? 35 : 1;
    const double xlo = lo - 0.04 * (hi - lo), xhi = hi + 0.04 * (hi - lo);
    const double px = left + (x - xlo) / (xhi - xlo) * 380;
    // The optimum's vertical bar at its value in both panels; nothing of its colour at the
    // range's far end.
    EXPECT_GT(png.count(ring, 40, px - 1, 100, px + 2, 390), 10) << k;
    EXPECT_GT(png.count(ring, 40, px - 1, 430, px + 2, 690), 10) << k;
    const double far = left + (hi - xlo) / (xhi - xlo) * 380;
    EXPECT_EQ(png.count(ring, 40, far - 3, 100, far + 4, 390), 0) << k;
    // The shaded standard error (the fit's colour at 18 % over white).
    const Rgb shade{1 - 0.18 * (1 - 0.12), 1 - 0.18 * (1 - 0.35), 1 - 0.18 * (1 - 0.70)};
    EXPECT_GT(png.count(shade, 8, left, 100, left + 380, 390), 2000) << k;
  }
  // The sweep's plots include it for an optimise sweep, and no surface without an optimum.
  const auto all = write_sweep_plots(optimised(), dir);
  EXPECT_EQ(all.size(), 3u);
  SweepData plain = optimised();
  plain.optimum.reset();
  EXPECT_FALSE(write_sweep_surface_plot(plain, dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mushy::results
