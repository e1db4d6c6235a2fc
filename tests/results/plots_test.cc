// PNG plots: the expected files at the expected size, and a snapshot whose grains carry the
// colour the map assigns to their |sin φ|.
#include "orchestrator/results/plots.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/snapshot.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

struct PngSize {
  uint32_t width = 0, height = 0;
};

// Width and height from the IHDR chunk, after checking the PNG signature.
PngSize png_size(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h) || std::string(h + 12, h + 16) != "IHDR") return {};
  auto be32 = [](const unsigned char* b) {
    return (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | b[3];
  };
  return {be32(h + 16), be32(h + 20)};
}

struct Pixel {
  int r, g, b;
};

Pixel pixel_at(const std::filesystem::path& png, double x, double y) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<int>(y) * stride);
  const uint32_t argb = row[static_cast<int>(x)];  // opaque, so no premultiplication to undo
  cairo_surface_destroy(s);
  return {static_cast<int>((argb >> 16) & 0xff), static_cast<int>((argb >> 8) & 0xff),
          static_cast<int>(argb & 0xff)};
}

void expect_colour(Pixel p, Rgb c) {
  EXPECT_NEAR(p.r, 255.0 * c.r, 1.5);
  EXPECT_NEAR(p.g, 255.0 * c.g, 1.5);
  EXPECT_NEAR(p.b, 255.0 * c.b, 1.5);
}

TEST(ColormapTest, RunsFromDarkPurpleToYellowAndClamps) {
  const Rgb lo = viridis(0), hi = viridis(1);
  EXPECT_NEAR(lo.r, 0x44 / 255.0, 1e-12);
  EXPECT_NEAR(hi.g, 0xE7 / 255.0, 1e-12);
  const Rgb below = viridis(-1), above = viridis(2);
  EXPECT_EQ(below.b, lo.b);
  EXPECT_EQ(above.r, hi.r);
  // Luminance grows monotonically (perceptual ordering).
  double last = -1;
  for (int i = 0; i <= 100; ++i) {
    const Rgb c = viridis(i / 100.0);
    const double y = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(y, last) << i;
    last = y;
  }
}

class PlotsTest : public ::testing::Test {
 protected:
  void write(const std::string& name) {
    dir_ = scratch_dir(name);
    write_run(dir_ / "run.h5", run_);
    written_ = write_plots(dir_ / "run.h5", dir_ / "plots");
  }
  bool was_written(const std::string& file) const {
    return std::find(written_.begin(), written_.end(), dir_ / "plots" / file) != written_.end();
  }
  std::filesystem::path dir_;
  SyntheticRun run_;
  std::vector<std::filesystem::path> written_;
};

TEST_F(PlotsTest, WritesTheCurvesAndASnapshotPerFrameAtTheExpectedSize) {
  write("all_plots");
  for (const char* name : {"alignment.png", "pressure.png", "snapshot_000.png", "snapshot_021.png",
                           "snapshot_042.png"}) {
    EXPECT_TRUE(was_written(name)) << name;
    const PngSize size = png_size(dir_ / "plots" / name);
    EXPECT_EQ(size.width, 900u) << name;
    EXPECT_EQ(size.height, 700u) << name;
  }
  EXPECT_EQ(written_.size(), 5u);
  // White background in the corner, outside the axes.
  expect_colour(pixel_at(dir_ / "plots" / "alignment.png", 3, 3), {1, 1, 1});
}

TEST_F(PlotsTest, NoPressurePlotWithoutAnyFinitePressure) {
  run_.magnet_pressure = false;
  run_.interface_pressure = false;
  write("no_pressure");
  EXPECT_FALSE(was_written("pressure.png"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "plots" / "pressure.png"));
  EXPECT_TRUE(was_written("alignment.png"));
}

TEST_F(PlotsTest, AGrainIsFilledWithTheColourOfItsSinPhi) {
  write("snapshot_colour");
  const internal::ResultsFile file(dir_ / "run.h5");
  for (const auto& [name, png] :
       {std::pair{"frame_0000", "snapshot_000.png"}, std::pair{"frame_0002", "snapshot_042.png"}}) {
    const auto frame = file.frame(name);
    const auto canvas = internal::snapshot_canvas(frame);
    // Grain 0 is the large one; its centre pixel is well inside the ellipse.
    const double x = canvas.px(1e3 * frame.position[0]);
    const double y = canvas.py(1e3 * frame.position[1]);
    const double expected = std::abs(std::cos(grain_angle(0, static_cast<int>(frame.increment))));
    SCOPED_TRACE(png);
    expect_colour(pixel_at(dir_ / "plots" / png, x, y), viridis(expected));
    // A small grain with another orientation has another colour: the map is per grain.
    const double x3 = canvas.px(1e3 * frame.position[6]);
    const double y3 = canvas.py(1e3 * frame.position[7]);
    expect_colour(pixel_at(dir_ / "plots" / png, x3, y3),
                  viridis(std::abs(std::cos(grain_angle(3, static_cast<int>(frame.increment))))));
  }
}

TEST_F(PlotsTest, SnapshotHasEqualAspect) {
  write("aspect");
  const internal::ResultsFile file(dir_ / "run.h5");
  const auto canvas = internal::snapshot_canvas(file.frame("frame_0002"));
  const double sx = canvas.px(1.0) - canvas.px(0.0);
  const double sy = canvas.py(0.0) - canvas.py(1.0);
  EXPECT_NEAR(sx, sy, 1e-9 * sx);
}

}  // namespace
}  // namespace mushy::results::testing
