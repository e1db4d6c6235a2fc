// The crop of a real deal.II capsule's magnet [3.1]: the largest rectangle the run reports
// against the brute force (tests/dem/crop_brute_force.h) on the interface the FEM returned,
// with flat, concave and convex dies, and C = (V - V_a) / V from that polygon's own area.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "run_command.h"
#include "tests/dem/crop_brute_force.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::dims_of;
using results::testing::H5File;
using results::testing::read_all;

class CropOfTheFemInterface : public ::testing::TestWithParam<const char*> {};

TEST_P(CropOfTheFemInterface, IsTheLargestRectangleInsideIt) {
  const std::string angle = GetParam();
  const auto dir = scratch("crop_" + std::to_string(std::stoi(angle) + 10));
  const Outcome o = run("run " + (kSource / "cases/plane_strain_capsule.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set grains.count=40 --set stroke.final_reduction=20% "
                        "--set stroke.increments=3 --set output.frames_at=[20%] "
                        "--set \"fem.die_angle=" +
                        angle + " deg\"");
  ASSERT_EQ(o.status, 0) << o.output;
  H5File h5((dir / "plane_strain_capsule/results.h5").string());
  const auto coords = read_all(h5.id(), "/interface/coords");
  const auto d = dims_of(h5.id(), "/interface/coords");
  ASSERT_EQ(d.size(), 3u);
  const std::size_t nodes = d[1], last = d[0] - 1;
  std::vector<testing::BrutePoint> poly;
  double area = 0, xlo = 1e9, xhi = -1e9, ylo = 1e9, yhi = -1e9;
  for (std::size_t k = 0; k < nodes; ++k) {
    const double x = coords[(last * nodes + k) * 2], y = coords[(last * nodes + k) * 2 + 1];
    poly.push_back({x, y});
    xlo = std::min(xlo, x);
    xhi = std::max(xhi, x);
    ylo = std::min(ylo, y);
    yhi = std::max(yhi, y);
  }
  for (std::size_t i = 0, j = nodes - 1; i < nodes; j = i++)  // shoelace
    area += 0.5 * (poly[j].x * poly[i].y - poly[i].x * poly[j].y);
  ASSERT_GT(area, 0);
  const auto rect = read_all(h5.id(), "/crop/rectangle");
  ASSERT_GE(rect.size(), 4u);
  const double x0 = rect[rect.size() - 4], y0 = rect[rect.size() - 3];
  const double x1 = rect[rect.size() - 2], y1 = rect[rect.size() - 1];
  const double reported = (x1 - x0) * (y1 - y0);
  const auto brute = testing::brute_force_rectangle(poly, 800);
  // The grid moves each side by at most half a cell; the search resolves bottom and top to a
  // height step (400 samples).
  const double tol =
      (x1 - x0) * brute.cell_h + (y1 - y0) * brute.cell_w + (x1 - x0) * (yhi - ylo) / 399;
  EXPECT_NEAR(reported, brute.area, tol)
      << "brute force " << brute.x0 << ".." << brute.x1 << " x " << brute.y0 << ".." << brute.y1;
  // The magnet is not a rectangle any more at 20 %: the crop is a loss.
  EXPECT_LT(reported, area * (1 - 1e-3));
  // Inside the polygon (to the search's height step, 400 samples).
  const double step = 2 * (yhi - ylo) / 399;
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 200.0;
    EXPECT_TRUE(testing::inside(poly, x0 + step + t * (x1 - x0 - 2 * step), y0 + step));
    EXPECT_TRUE(testing::inside(poly, x0 + step + t * (x1 - x0 - 2 * step), y1 - step));
    EXPECT_TRUE(testing::inside(poly, x0 + step, y0 + step + t * (y1 - y0 - 2 * step)));
    EXPECT_TRUE(testing::inside(poly, x1 - step, y0 + step + t * (y1 - y0 - 2 * step)));
  }
  const auto c = read_all(h5.id(), "/metrics/crop_loss");
  EXPECT_NEAR(c.back(), (area - reported) / area, 1e-6 + 1e-3 * c.back());
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(DieAngles, CropOfTheFemInterface, ::testing::Values("0", "5", "-2"),
                         [](const auto& info) {
                           return std::string(info.param[0] == '-' ? "minus" : "plus") +
                                  (info.param[0] == '-' ? info.param + 1 : info.param) + "deg";
                         });

}  // namespace
}  // namespace mushy::e2e
