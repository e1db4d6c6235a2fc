// Opt-in viewer tests (ctest label "viewer"): ParaView (pvbatch under xvfb-run) opens what a
// run leaves and renders `mushy view`'s script headless, for a 2D, a 3D, a deal.II and a billet
// run; the movie of `mushy plot --movie` is counted. Each test is skipped, saying why, when its
// tool is not installed (Debian: apt-get install python3-paraview xvfb ffmpeg).
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "tests/e2e/run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::viewer {
namespace {

using e2e::kBin;
using e2e::kSource;
using results::testing::H5File;
using results::testing::link_exists;
using results::testing::number_attr;
using results::testing::read_all;

// Runs a shell command, stdout and stderr together.
e2e::Outcome shell(const std::string& cmd) {
  e2e::Outcome o;
  FILE* pipe = popen(("timeout 180 " + cmd + " 2>&1").c_str(), "r");
  if (!pipe) return o;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) o.output += buf;
  const int st = pclose(pipe);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return o;
}

// pvbatch under a virtual X server of 24-bit depth. xvfb-run -a can lose its server on a busy
// machine ("bad X server connection", SIGABRT): one more try then.
e2e::Outcome pvbatch(const std::string& args) {
  const std::string cmd = "xvfb-run -a -s '-screen 0 1920x1080x24' pvbatch " + args;
  e2e::Outcome o = shell(cmd);
  if (o.status != 0 && o.output.find("X server") != std::string::npos) o = shell(cmd);
  return o;
}

bool installed(const std::string& program) {
  return std::system(("command -v " + program + " > /dev/null 2>&1").c_str()) == 0;
}

// x0, x1, y0, y1, z0, z1.
using Box = std::array<double, 6>;

Box empty_box() {
  return {INFINITY, -INFINITY, INFINITY, -INFINITY, INFINITY, -INFINITY};
}

void grow(Box& b, size_t axis, double lo, double hi) {
  b[2 * axis] = std::min(b[2 * axis], lo);
  b[2 * axis + 1] = std::max(b[2 * axis + 1], hi);
}

// The true extent of a frame's grains (m), from results.h5 alone: a spheroid of semi-axes a
// along its unit axis n and b across reaches sqrt(a² n_i² + b² (1 − n_i²)) along axis i; in 2D
// the glyph is that spheroid with n = (cos angle, sin angle, 0) about z = 0.
Box grain_bounds(hid_t f, const std::string& frame) {
  const bool three_d = link_exists(f, frame + "/axis");
  const auto pos = read_all(f, frame + "/position");
  const auto ab = read_all(f, frame + "/semi_axes");
  const auto orient = read_all(f, frame + (three_d ? "/axis" : "/angle"));
  Box b = empty_box();
  for (size_t i = 0; i < ab.size() / 2; ++i) {
    double n[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    for (size_t k = 0; k < (three_d ? 3u : 2u); ++k) c[k] = pos[(three_d ? 3 : 2) * i + k];
    if (three_d) {
      for (size_t k = 0; k < 3; ++k) n[k] = orient[3 * i + k];
    } else {
      n[0] = std::cos(orient[i]);
      n[1] = std::sin(orient[i]);
    }
    const double a = ab[2 * i], r = ab[2 * i + 1];
    for (size_t k = 0; k < 3; ++k) {
      const double h = std::sqrt(a * a * n[k] * n[k] + r * r * (1 - n[k] * n[k]));
      grow(b, k, c[k] - h, c[k] + h);
    }
  }
  return b;
}

std::vector<std::string> frames_of(hid_t f) {
  std::vector<std::string> names;
  for (int k = 0;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frames/frame_%04d", k);
    if (!link_exists(f, name)) break;
    names.emplace_back(name);
  }
  return names;
}

double largest_semi_axis(hid_t f, const std::string& frame) {
  const auto ab = read_all(f, frame + "/semi_axes");
  return *std::max_element(ab.begin(), ab.end());
}

// "KEY NAME TIME v..." lines of a probe's output: (key, name) -> rows of (time, values).
struct Lines {
  std::map<std::string, std::vector<std::vector<double>>> rows;
  std::map<std::string, std::set<std::string>> arrays;
};

Lines read_lines(const std::filesystem::path& path) {
  Lines l;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key, name;
    s >> key;
    if (key == "arrays") {
      s >> name;
      for (std::string a; s >> a;) l.arrays[name].insert(a);
      continue;
    }
    if (key == "part" || key == "bounds") s >> name;
    std::vector<double> v;
    for (double x; s >> x;) v.push_back(x);
    l.rows[key + (name.empty() ? "" : " " + name)].push_back(v);
  }
  return l;
}

// A picture with content: not the background alone, several colours.
struct PictureStats {
  int width = 0, height = 0;
  double foreground = 0;  // fraction of pixels not white
  size_t colours = 0;     // distinct colours at 5 bits per channel
};

PictureStats picture(const std::filesystem::path& png) {
  PictureStats p;
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) return p;
  p.width = cairo_image_surface_get_width(s);
  p.height = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* d = cairo_image_surface_get_data(s);
  std::set<int> colours;
  size_t fg = 0;
  for (int y = 0; y < p.height; ++y) {
    for (int x = 0; x < p.width; ++x) {
      const unsigned char* px = d + y * stride + 4 * x;
      colours.insert((px[2] >> 3) << 10 | (px[1] >> 3) << 5 | (px[0] >> 3));
      if (px[0] < 245 || px[1] < 245 || px[2] < 245) ++fg;
    }
  }
  cairo_surface_destroy(s);
  p.colours = colours.size();
  p.foreground = static_cast<double>(fg) / (static_cast<double>(p.width) * p.height);
  return p;
}

class Viewer : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!installed("pvbatch") || !installed("xvfb-run"))
      GTEST_SKIP() << "viewer test skipped: pvbatch and xvfb-run are not installed (Debian: "
                      "apt-get install python3-paraview xvfb)";
  }

  // Runs a case into a fresh folder; returns the run's directory.
  std::filesystem::path run_case(const std::string& name, const std::string& case_file,
                                 const std::string& sets) {
    const auto out = e2e::scratch("viewer_" + name);
    const auto o =
        e2e::run("run " + (kSource / case_file).string() + " --set run.output_dir=" + out.string() +
                 " --set output.progress=false " + sets);
    EXPECT_EQ(o.status, 0) << o.output;
    return out / std::filesystem::path(case_file).stem();
  }

  // The documented recipe on every part file: the glyphs' bounds are the grains' true extent at
  // every stored reduction, and each part file holds that part alone.
  void check_recipe(const std::filesystem::path& dir) {
    const auto probe = dir / "recipe.txt";
    const auto o = pvbatch((kSource / "tests/viewer/recipe_probe.py").string() + " " +
                           dir.string() + " " + probe.string());
    ASSERT_EQ(o.status, 0) << o.output;
    const Lines l = read_lines(probe);
    H5File h5((dir / "results.h5").string());
    const auto frames = frames_of(h5.id());
    const auto& glyphs = l.rows.at("glyph");
    ASSERT_EQ(glyphs.size(), frames.size());
    EXPECT_TRUE(l.arrays.at("grains").count("glyph_scale"));
    for (size_t k = 0; k < frames.size(); ++k) {
      const Box want = grain_bounds(h5.id(), frames[k]);
      // A sphere of 24 × 16 facets falls short of the true surface by < 1 % of a semi-axis.
      const double tol = 0.02 * largest_semi_axis(h5.id(), frames[k]);
      EXPECT_NEAR(glyphs[k][0], number_attr(h5.id(), frames[k], "reduction"), 1e-9);
      for (size_t i = 0; i < 6; ++i)
        EXPECT_NEAR(glyphs[k][1 + i], want[i], tol) << frames[k] << " bound " << i;
    }
    if (l.arrays.count("liquid")) {  // the cells alone: cell fields, no grain glyph arrays
      EXPECT_TRUE(l.arrays.at("liquid").count("pressure"));
      EXPECT_FALSE(l.arrays.at("liquid").count("glyph_scale"));
    }
  }

  // mushy view, rendered headless: a picture with content, the glyphs inside the magnet.
  void check_view(const std::filesystem::path& dir, const std::string& expect_parts) {
    const auto o = e2e::run("view " + dir.string());
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_NE(o.output.find("view.py"), std::string::npos) << o.output;
    const auto png = dir / "view_test.png", report = dir / "view_test.txt";
    const auto r = pvbatch((dir / "view.py").string() + " --png " + png.string() +
                           " --size 960x640 --report " + report.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const PictureStats p = picture(png);
    EXPECT_EQ(p.width, 960);
    EXPECT_EQ(p.height, 640);
    EXPECT_GT(p.foreground, 0.08) << "the picture is mostly background";
    EXPECT_GT(p.colours, 40u) << "too few colours: grains, bars and mesh should all show";
    const Lines l = read_lines(report);
    for (const auto& part : {std::string("grains"), expect_parts}) {
      EXPECT_TRUE(l.rows.count("bounds " + part)) << part;
    }
    const auto g = l.rows.at("bounds grains").back();  // time, x0 .. z1 in mm
    H5File h5((dir / "results.h5").string());
    const auto frames = frames_of(h5.id());
    const std::string last = frames.back();
    if (l.rows.count("bounds interface")) {
      const auto m = l.rows.at("bounds interface").back();
      const double slack = 0.03 * std::max(m[2] - m[1], m[(m[6] > m[5]) ? 6 : 4] - m[3]);
      const bool three_d = link_exists(h5.id(), last + "/axis");
      const double radius = std::max(-m[1], m[2]);
      EXPECT_GE(g[1], m[1] - slack);
      EXPECT_LE(g[2], m[2] + slack);
      if (three_d) {  // the section in the plane y = 0: the magnet is |y| <= R, z as the section
        EXPECT_GE(g[3], -radius - slack);
        EXPECT_LE(g[4], radius + slack);
        EXPECT_GE(g[5], m[5] - slack);
        EXPECT_LE(g[6], m[6] + slack);
      } else {
        EXPECT_GE(g[3], m[3] - slack);
        EXPECT_LE(g[4], m[4] + slack);
      }
    } else {  // a billet: between the dies
      const double lower = 1e3 * number_attr(h5.id(), last, "lower_die");
      const double upper = 1e3 * number_attr(h5.id(), last, "upper_die");
      const bool three_d = link_exists(h5.id(), last + "/axis");
      const double slack = 0.03 * (upper - lower);
      EXPECT_GE(g[three_d ? 5 : 3], lower - slack);
      EXPECT_LE(g[three_d ? 6 : 4], upper + slack);
    }
    // And the glyphs are the grains' true extent (the view's camera is set from it).
    const Box want = grain_bounds(h5.id(), last);
    for (size_t i = 0; i < 6; ++i)
      EXPECT_NEAR(g[1 + i], 1e3 * want[i], 1e3 * 0.02 * largest_semi_axis(h5.id(), last)) << i;
  }
};

TEST_F(Viewer, PlaneStrainCapsuleRendersAndLoadsWithTheRecipe) {
  const auto dir = run_case("2d", "cases/tests/small_capsule.toml", "");
  check_view(dir, "interface");
  check_recipe(dir);
}

TEST_F(Viewer, AxisymmetricSpheroidsRenderAndLoadWithTheRecipe) {
  const auto dir = run_case("3d", "cases/tests/small_spheroids_3d.toml", "");
  check_view(dir, "interface");
  check_recipe(dir);
}

TEST_F(Viewer, DealiiCapsuleWithItsMeshRendersAndLoadsWithTheRecipe) {
  if (!std::filesystem::exists(kBin / "fem_dealii")) GTEST_SKIP() << "fem_dealii not built";
  const auto dir = run_case("dealii", "cases/plane_strain_capsule.toml",
                            "--set grains.count=60 --set stroke.final_reduction=3% "
                            "--set stroke.increments=3 --set fem.element_size=1mm "
                            "--set output.frames_at=[0%,1%,2%,3%]");
  check_view(dir, "fem");
  check_recipe(dir);
}

TEST_F(Viewer, BilletWithLiquidCellsRendersAndLoadsWithTheRecipe) {
  const auto dir = run_case("billet", "cases/billet_discs_2d.toml",
                            "--set grains.count=80 --set stroke.final_reduction=2% "
                            "--set stroke.increments=2 --set output.frames_at=[0%,1%,2%]");
  check_view(dir, "liquid");
  check_recipe(dir);
}

// One movie frame per stored frame, at the frame rate asked: with the default frames (every
// 2 %), small_capsule's 4 increments to 20 % store the packed state and each increment.
class Movie : public ::testing::Test {};

TEST_F(Movie, Mp4HasAFramePerStoredFrameAndTheDuration) {
  if (!installed("ffmpeg") || !installed("ffprobe"))
    GTEST_SKIP() << "movie test skipped: ffmpeg is not installed (Debian: apt-get install ffmpeg)";
  const auto out = e2e::scratch("viewer_movie");
  ASSERT_EQ(e2e::run("run " + (kSource / "cases/tests/small_capsule.toml").string() +
                     " --set run.output_dir=" + out.string() + " --set output.frames_at=[]")
                .status,
            0);
  const auto dir = out / "small_capsule";
  const auto o = e2e::run("plot " + dir.string() + " --movie --fps 4 --size 640x480");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("5 frames, 1.25 s"), std::string::npos) << o.output;
  const auto probe = shell(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,avg_frame_rate -show_entries format=duration -of "
      "default=noprint_wrappers=1 " +
      (dir / "movie.mp4").string());
  ASSERT_EQ(probe.status, 0) << probe.output;
  EXPECT_NE(probe.output.find("nb_read_frames=5"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("width=640"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("height=480"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("avg_frame_rate=4/1"), std::string::npos) << probe.output;
  const auto d = probe.output.find("duration=");
  ASSERT_NE(d, std::string::npos);
  EXPECT_NEAR(std::stod(probe.output.substr(d + 9)), 1.25, 0.01) << probe.output;
}

}  // namespace
}  // namespace mushy::viewer
