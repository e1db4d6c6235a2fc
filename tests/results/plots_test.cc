// PNG plots: the expected files at the expected size, and a snapshot whose grains carry the
// colour the map assigns to their |sin φ|.
#include "orchestrator/results/plots.h"

#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/impl/fem_plot.h"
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

// Each snapshot is framed on the magnet's extent at its own reduction: the axes hold the frame's
// extent tightly in one direction and with little room in the other, and as the magnet
// flattens the picture gets lower (it does not keep the initial square).
TEST_F(PlotsTest, SnapshotsAreFramedOnTheMagnetsCurrentExtent) {
  write("framing");
  const internal::ResultsFile file(dir_ / "run.h5");
  int last_height = 1 << 20;
  for (const auto& name : file.frame_names()) {
    SCOPED_TRACE(name);
    const auto frame = file.frame(name);
    const auto [x, y] = internal::snapshot_extent(frame);
    const auto canvas = internal::snapshot_canvas(frame);
    const double rx = (canvas.x_range().hi - canvas.x_range().lo) / (x.hi - x.lo);
    const double ry = (canvas.y_range().hi - canvas.y_range().lo) / (y.hi - y.lo);
    EXPECT_NEAR(std::min(rx, ry), 1.0, 1e-9);
    EXPECT_LT(std::max(rx, ry), 1.25) << "the magnet fills most of the picture";
    EXPECT_LT(canvas.height(), last_height) << "the magnet got flatter";
    last_height = canvas.height();
  }
}

TEST_F(PlotsTest, WritesTheCurvesAndASnapshotPerFrameAtTheExpectedSize) {
  write("all_plots");
  for (const char* name : {"alignment.png", "pressure.png", "snapshot_000.png", "snapshot_021.png",
                           "snapshot_042.png"}) {
    EXPECT_TRUE(was_written(name)) << name;
    const PngSize size = png_size(dir_ / "plots" / name);
    EXPECT_EQ(size.width, 900u) << name;
    if (std::string(name).starts_with("snapshot")) {  // as high as the magnet asks
      EXPECT_GE(size.height, 335u) << name;
      EXPECT_LE(size.height, 1035u) << name;
    } else {
      EXPECT_EQ(size.height, 700u) << name;
    }
  }
  EXPECT_EQ(written_.size(), 5u);
  // White background in the corner, outside the axes.
  expect_colour(pixel_at(dir_ / "plots" / "alignment.png", 3, 3), {1, 1, 1});
}

// Two-way runs add coupling.png (iterates per increment); one-way runs have none.
TEST_F(PlotsTest, CouplingPlotOnlyForTwoWayRuns) {
  run_.coupling = true;
  write("coupling_plot");
  EXPECT_TRUE(was_written("coupling.png"));
  const PngSize size = png_size(dir_ / "plots" / "coupling.png");
  EXPECT_EQ(size.width, 900u);
  run_.coupling = false;
  write("no_coupling_plot");
  EXPECT_FALSE(was_written("coupling.png"));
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

// ------------------------------------------------------------ the billet (mode "none")

TEST(CoolWarmTest, BlueThroughGreyToRed) {
  const Rgb lo = cool_warm(0), mid = cool_warm(0.5), hi = cool_warm(1);
  EXPECT_GT(lo.b, lo.r);
  EXPECT_GT(hi.r, hi.b);
  EXPECT_NEAR(mid.r, mid.g, 1e-12);  // neutral in the middle
  EXPECT_NEAR(mid.g, mid.b, 1e-12);
  EXPECT_EQ(cool_warm(-1).b, lo.b);
  EXPECT_EQ(cool_warm(2).r, hi.r);
}

internal::FrameData cells_with(std::vector<double> pressure, std::vector<uint32_t> status) {
  internal::FrameData f;
  f.count = 3;
  f.position = {0, 0, 1, 0, 0, 1};
  f.semi_axes = {1, 1, 1, 1, 1, 1};
  for (size_t i = 0; i < pressure.size(); ++i)
    f.liquid_cells.insert(f.liquid_cells.end(), {0, 1, 2});
  f.liquid_pressure = pressure;
  f.liquid_solid_fraction.assign(pressure.size(), 0.5);
  f.liquid_status = status;
  return f;
}

TEST(PressureScaleTest, DivergingAboutZeroOnlyForBothSignsAndOverActiveCellsOnly) {
  EXPECT_FALSE(internal::pressure_scale(cells_with({1e6}, {2})).has_value()) << "a hole only";
  EXPECT_FALSE(internal::pressure_scale(cells_with({}, {})).has_value());

  const auto both = internal::pressure_scale(cells_with({-1e6, 5e5, 9e9}, {0, 1, 3}));
  ASSERT_TRUE(both.has_value());
  EXPECT_TRUE(both->diverging);
  EXPECT_EQ(both->lo, -1e6);  // symmetric: 0 is the neutral middle
  EXPECT_EQ(both->hi, 1e6);   // the exterior cell's 9e9 does not count
  EXPECT_EQ(both->unit_name, "MPa");
  const Rgb zero = both->colour(0.0), mid = cool_warm(0.5);
  EXPECT_NEAR(zero.r, mid.r, 1e-12);
  EXPECT_NEAR(zero.b, mid.b, 1e-12);

  const auto small = internal::pressure_scale(cells_with({2e3, 1e3, -5e3}, {0, 1, 2}));
  ASSERT_TRUE(small.has_value());
  EXPECT_FALSE(small->diverging) << "the negative one is a hole";
  EXPECT_EQ(small->lo, 1e3);
  EXPECT_EQ(small->hi, 2e3);
  EXPECT_EQ(small->unit_name, "kPa");
  EXPECT_EQ(small->unit, 1e3);
  const Rgb top = small->colour(2e3), vtop = viridis(1);
  EXPECT_NEAR(top.g, vtop.g, 1e-12);
}

TEST(FrameDataTest, AllDiscsOnlyWhenEverySemiAxisPairIsEqual) {
  auto f = cells_with({}, {});
  EXPECT_TRUE(f.all_discs());
  f.semi_axes[3] = 0.5;
  EXPECT_FALSE(f.all_discs());
}

class BilletPlotsTest : public PlotsTest {
 protected:
  void SetUp() override { run_.billet = true; }
  // The pixel colour at a point given in metres on a frame's snapshot.
  Pixel at(const std::string& frame_name, const std::string& png, double x, double y) {
    const internal::ResultsFile file(dir_ / "run.h5");
    const auto canvas = internal::snapshot_canvas(file.frame(frame_name));
    return pixel_at(dir_ / "plots" / png, canvas.px(1e3 * x), canvas.py(1e3 * y));
  }
  // The centroid of cell c in a frame.
  std::pair<double, double> centroid(int c, int k) const {
    const auto f = frame(run_, k);
    double x = 0, y = 0;
    for (uint32_t v : kCellVertices[c]) {
      x += f.position(2 * v) / 3;
      y += f.position(2 * v + 1) / 3;
    }
    return {x, y};
  }
};

TEST_F(BilletPlotsTest, WritesTheLiquidAndVolumePlotsWhenTheSeriesExist) {
  write("billet_plots");
  for (const char* name : {"alignment.png", "liquid.png", "volume.png", "snapshot_000.png",
                           "snapshot_021.png", "snapshot_042.png"}) {
    EXPECT_TRUE(was_written(name)) << name;
    const PngSize size = png_size(dir_ / "plots" / name);
    EXPECT_EQ(size.width, 900u) << name;
    EXPECT_GE(size.height, 335u) << name;
    EXPECT_LE(size.height, 1035u) << name;
    if (!std::string(name).starts_with("snapshot")) {
      EXPECT_EQ(size.height, 700u) << name;
    }
  }
}

TEST_F(BilletPlotsTest, NoLiquidOrVolumePlotWithoutTheSeries) {
  run_.billet = false;
  write("no_liquid_plots");
  EXPECT_FALSE(was_written("liquid.png"));
  EXPECT_FALSE(was_written("volume.png"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "plots" / "volume.png"));
}

TEST_F(BilletPlotsTest, ActiveCellsCarryTheirPressureOnADivergingMapAndExteriorOnesNone) {
  write("billet_cells");
  // Frame 1 at increment 3: cells 0..3 at 4e5 × (-1, 0, 1, 2) Pa; both signs, so the map is
  // symmetric about 0 over ±8e5 Pa: t = 0.25, 0.5, 0.75, 1.
  const double t[] = {0.25, 0.5, 0.75, 1.0};
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE("cell " + std::to_string(c));
    const auto [x, y] = centroid(c, 3);
    expect_colour(at("frame_0001", "snapshot_021.png", x, y), cool_warm(t[c]));
  }
  // The exterior cell is not drawn: the background shows.
  const auto [x, y] = centroid(4, 3);
  expect_colour(at("frame_0001", "snapshot_021.png", x, y), {1, 1, 1});
}

TEST_F(BilletPlotsTest, OneSignedPressuresUseTheSequentialMapOverTheirRange) {
  run_.pressure_offset = 1;  // cells 0..3 at 4e5 × (1, 2, 3, 4) Pa at increment 3
  write("billet_sequential");
  for (int c = 0; c < 4; ++c) {
    SCOPED_TRACE("cell " + std::to_string(c));
    const auto [x, y] = centroid(c, 3);
    expect_colour(at("frame_0001", "snapshot_021.png", x, y), viridis(c / 3.0));
  }
}

TEST_F(BilletPlotsTest, DiscsAreNeutralWithoutASinPhiBarAndTheDiesAreDrawn) {
  write("billet_discs");
  const internal::ResultsFile file(dir_ / "run.h5");
  const auto f1 = file.frame("frame_0001");
  const auto canvas = internal::snapshot_canvas(f1);
  const auto png = dir_ / "plots" / "snapshot_021.png";
  // Grain centres: the light neutral fill, whatever their angle.
  for (int g : {0, 4, 5}) {
    expect_colour(
        pixel_at(png, canvas.px(1e3 * f1.position[2 * g]), canvas.py(1e3 * f1.position[2 * g + 1])),
        internal::kGrainNeutral);
  }
  // The bar beside the axes is the pressure's: its middle is the neutral middle of cool_warm.
  const double bar_x = canvas.right() + 41, bar_y = 0.5 * (canvas.top() + canvas.bottom());
  expect_colour(pixel_at(png, bar_x, bar_y), cool_warm(0.5));
  // The dies: dark lines across the plot at their heights (near the left edge, off the grains).
  for (double die : {upper_die(run_, 3), lower_die(run_, 3)}) {
    const double y = canvas.py(1e3 * die);
    int darkest = 255;
    for (int dy = -1; dy <= 1; ++dy)
      darkest = std::min(darkest, pixel_at(png, canvas.left() + 8, y + dy).g);
    EXPECT_LT(darkest, 60) << "no die line at y = " << die;
  }
  // Between the dies and the grains, nothing: background.
  expect_colour(pixel_at(png, canvas.left() + 8, canvas.py(1e3 * kBilletMid)), {1, 1, 1});
}

TEST_F(BilletPlotsTest, DiscsWithoutLiquidHaveNoColourBar) {
  run_.liquid_frames = false;
  write("billet_no_liquid");
  const internal::ResultsFile file(dir_ / "run.h5");
  const auto f1 = file.frame("frame_0001");
  const auto canvas = internal::snapshot_canvas(f1);
  const auto png = dir_ / "plots" / "snapshot_021.png";
  const double bar_x = canvas.right() + 41, bar_y = 0.5 * (canvas.top() + canvas.bottom());
  expect_colour(pixel_at(png, bar_x, bar_y), {1, 1, 1});
  expect_colour(pixel_at(png, canvas.px(1e3 * f1.position[0]), canvas.py(1e3 * f1.position[1])),
                internal::kGrainNeutral);
}

TEST_F(PlotsTest, EllipsesKeepTheSinPhiBar) {
  write("ellipse_bar");
  const internal::ResultsFile file(dir_ / "run.h5");
  const auto canvas = internal::snapshot_canvas(file.frame("frame_0001"));
  const double bar_x = canvas.right() + 41, bar_y = 0.5 * (canvas.top() + canvas.bottom());
  expect_colour(pixel_at(dir_ / "plots" / "snapshot_021.png", bar_x, bar_y), viridis(0.5));
}

// ------------------------------------------------------------ the FEM mesh (mesh backends)

// Pixels within `tol` (0..255 per channel) of a colour.
int count_pixels(const std::filesystem::path& png, Rgb c, double tol) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  int n = 0;
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) {
      const uint32_t p = row[x];
      if (std::abs(static_cast<double>((p >> 16) & 0xff) - 255 * c.r) <= tol &&
          std::abs(static_cast<double>((p >> 8) & 0xff) - 255 * c.g) <= tol &&
          std::abs(static_cast<double>(p & 0xff) - 255 * c.b) <= tol) {
        ++n;
      }
    }
  }
  cairo_surface_destroy(s);
  return n;
}

// Darkest green channel in a 3 x 3 block: a black line through the point reads low.
int darkest_near(const std::filesystem::path& png, double x, double y) {
  int darkest = 255;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) darkest = std::min(darkest, pixel_at(png, x + dx, y + dy).g);
  }
  return darkest;
}

class FemPlotsTest : public PlotsTest {
 protected:
  void SetUp() override {
    run_.fem_mesh = true;  // meshes at 0, 3, 6 (frames there too); a remesh at 4
    run_.die_angle = 0.05;
  }
};

TEST_F(FemPlotsTest, WritesTheLoadStrokeCurveAndAMeshFigurePerStoredMesh) {
  write("fem_plots");
  for (const char* name : {"fem_mesh_000.png", "fem_mesh_021.png", "fem_mesh_042.png"}) {
    EXPECT_TRUE(was_written(name)) << name;
    const PngSize size = png_size(dir_ / "plots" / name);
    EXPECT_EQ(size.width, 900u) << name;
    EXPECT_EQ(size.height, 700u) << name;
  }
  ASSERT_TRUE(was_written("load_stroke.png"));
  const auto load = dir_ / "plots" / "load_stroke.png";
  const PngSize size = png_size(load);
  EXPECT_EQ(size.width, 900u);
  EXPECT_EQ(size.height, 900u) << "two panels: load and magnet pressure";
  // Both curves are drawn: many pixels of the load's blue and the pressure's orange.
  EXPECT_GT(count_pixels(load, {0.12, 0.35, 0.70}, 2), 300);
  EXPECT_GT(count_pixels(load, {0.90, 0.45, 0.05}, 2), 300);
  // alignment, pressure, load-stroke; 3 snapshots; 3 meshes.
  EXPECT_EQ(written_.size(), 2u + 1 + 3 + 3);
}

TEST_F(FemPlotsTest, CellsCarryTheirStrainOnBothHalvesAndTheGrainsLieOnTop) {
  write("fem_cells");
  const internal::ResultsFile file(dir_ / "run.h5");
  const auto scale = internal::strain_scale(file);
  // The largest strain of the run: the last mesh's (r = 0.42, factor up to 2).
  EXPECT_NEAR(scale.hi, 0.42 * 2, 1e-12);
  const auto m = file.mesh("mesh_0006");
  const auto fr = file.frame("frame_0002");
  ASSERT_EQ(fr.increment, 6u);
  const auto canvas = internal::fem_mesh_canvas(m, &fr);
  const auto png = dir_ / "plots" / "fem_mesh_042.png";
  for (size_t e = 0; e < m.cell_count(); ++e) {
    double x = 0, y = 0;
    for (size_t v = 0; v < 4; ++v) {
      x += 0.25 * m.coords[2 * m.cells[4 * e + v]];
      y += 0.25 * m.coords[2 * m.cells[4 * e + v] + 1];
    }
    SCOPED_TRACE("cell " + std::to_string(e));
    const Rgb want = viridis(mesh_strain(run_, 6, static_cast<int>(e)) / scale.hi);
    expect_colour(pixel_at(png, canvas.px(1e3 * x), canvas.py(1e3 * y)), want);
    expect_colour(pixel_at(png, canvas.px(-1e3 * x), canvas.py(1e3 * y)), want);  // mirrored
  }
  // Grain centres (inside the cavity, which has no cells): the neutral fill.
  for (int g = 0; g < kGrains; ++g) {
    expect_colour(
        pixel_at(png, canvas.px(1e3 * fr.position[2 * g]), canvas.py(1e3 * fr.position[2 * g + 1])),
        internal::kGrainNeutral);
  }
}

TEST_F(FemPlotsTest, InclinedDiesAreDrawnInTheMeshFiguresAndTheSnapshots) {
  write("fem_dies");
  const internal::ResultsFile file(dir_ / "run.h5");
  const double t = std::tan(run_.die_angle);
  const auto m = file.mesh("mesh_0003");
  const auto fr = file.frame("frame_0001");
  struct Figure {
    internal::PlotCanvas canvas;
    std::filesystem::path png;
  };
  Figure figures[] = {{internal::fem_mesh_canvas(m, &fr), dir_ / "plots" / "fem_mesh_021.png"},
                      {internal::snapshot_canvas(fr), dir_ / "plots" / "snapshot_021.png"}};
  for (const auto& [canvas, png] : figures) {
    SCOPED_TRACE(png.filename().string());
    const double px = canvas.left() + 4;
    const double x = canvas.x_range().lo + 4 / (canvas.px(1) - canvas.px(0));  // mm
    // Concave: the lower face rises and the upper one falls with |x|.
    const double lower = 1e3 * fr.lower_die + std::abs(x) * t;
    const double upper = 1e3 * fr.upper_die - std::abs(x) * t;
    EXPECT_LT(darkest_near(png, px, canvas.py(lower)), 80) << "no lower die face";
    EXPECT_LT(darkest_near(png, px, canvas.py(upper)), 80) << "no upper die face";
    // Where a flat die would be, at the edge: nothing.
    EXPECT_GT(pixel_at(png, px, canvas.py(1e3 * fr.lower_die)).g, 200);
  }
}

TEST_F(PlotsTest, NoLoadStrokeOrMeshFiguresWithoutThem) {
  write("no_fem_plots");
  for (const auto& p : written_) {
    EXPECT_FALSE(p.filename().string().starts_with("fem_mesh")) << p;
    EXPECT_NE(p.filename(), "load_stroke.png");
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "plots" / "load_stroke.png"));
}

}  // namespace
}  // namespace mushy::results::testing
