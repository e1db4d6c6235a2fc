// The shipped deal.II case runs through the orchestrator and both services, shortened.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/e2e/run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

TEST(DealiiCase, PlaneStrainCapsuleRunsShortened) {
  const auto dir = scratch("dealii_case");
  const Outcome o = run("run " + (kSource / "cases/plane_strain_capsule_dealii.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set grains.count=60 --set stroke.final_reduction=10% "
                        "--set stroke.increments=5 --set output.progress=false");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "plane_strain_capsule_dealii/results.h5"));
  std::ifstream in(dir / "plane_strain_capsule_dealii/summary.txt");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("FEM dealii"), std::string::npos) << summary;
  EXPECT_NE(summary.find("completed"), std::string::npos) << summary;
}

// The axisymmetric capsule alone (run.mode = fem-only): no DEM service starts, the magnet keeps
// its volume over the 50 % stroke, meshes and fields land in results.h5 with the load curve.
TEST(DealiiCase, AxisymmetricCapsuleRunsTheFemAlone) {
  const auto dir = scratch("dealii_axisymmetric");
  const Outcome o = run("run " + (kSource / "cases/axisymmetric_capsule_fem.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set fem.element_size=1mm --set output.progress=false");
  ASSERT_EQ(o.status, 0) << o.output;
  const auto run_dir = dir / "axisymmetric_capsule_fem";
  EXPECT_FALSE(std::filesystem::exists(run_dir / "dem_service.log"));
  EXPECT_TRUE(std::filesystem::exists(run_dir / "load_stroke.png"));
  EXPECT_TRUE(std::filesystem::exists(run_dir / "fem_mesh_050.png"));
  EXPECT_FALSE(std::filesystem::exists(run_dir / "alignment.png"));
  const hid_t f = H5Fopen((run_dir / "results.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(results::testing::string_attr(f, "/", "status"), "completed");
  EXPECT_EQ(results::testing::number_attr(f, "/fem/mesh_0025", "axisymmetric"), 1.0);
  const auto volume = results::testing::read_all(f, "/metrics/magnet_volume");
  ASSERT_EQ(volume.size(), 26u);
  // Magnet volume of a 10 mm x 10 mm cylinder, held to 1e-4 over the stroke [spec 2].
  const double v0 = 3.14159265358979 * 25e-6 * 10e-3;
  for (const double v : volume) EXPECT_NEAR(v / v0, 1.0, 1e-4);
  const auto load = results::testing::read_all(f, "/metrics/die_load");
  EXPECT_GT(load.back(), load[1]);  // the load rises as the capsule spreads and hardens
  H5Fclose(f);
}

// An axisymmetric scene with plane-strain grains is refused before anything starts, naming
// what is allowed.
TEST(DealiiCase, AxisymmetricWithEllipsesIsRefusedClearly) {
  const Outcome o = run("validate " + (kSource / "cases/axisymmetric_capsule_fem.toml").string() +
                        " --set run.mode=one-way --set grains.shape=ellipse");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.output.find("allowed: spheroid, sphere"), std::string::npos) << o.output;
}

// The chapter-4 grains in the deal.II capsule (issue 5: "must run with it"): 30 spheroids,
// 2 increments to 10 %. The DEM's wall is the deal.II interface revolved, so the DEM's solid
// fraction times the FEM's magnet volume is the grains' volume at every increment, and every
// grain centre stays inside the section the FEM reports.
TEST(DealiiCase, SpheroidsRunInTheAxisymmetricDealiiCapsule) {
  const auto dir = scratch("dealii_spheroids");
  const Outcome o = run("run " + (kSource / "cases/chapter4/spheroids_3d.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set fem.backend=dealii --set fem.element_size=1mm"
                        " --set grains.count=30 --set stroke.final_reduction=10%"
                        " --set stroke.increments=2 --set output.progress=false"
                        " --set output.frames_at=[\"0%\",\"10%\"]");
  ASSERT_EQ(o.status, 0) << o.output;
  const auto h5 = dir / "spheroids_3d/results.h5";
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto ab = results::testing::read_all(f, "/frames/frame_0000/semi_axes");
  double vg = 0.0;
  for (std::size_t i = 0; i + 1 < ab.size(); i += 2)
    vg += 4.0 / 3.0 * 3.14159265358979323846 * ab[i] * ab[i + 1] * ab[i + 1];
  const auto phi = results::testing::read_all(f, "/metrics/solid_fraction");
  const auto v = results::testing::read_all(f, "/metrics/magnet_volume");
  ASSERT_EQ(phi.size(), 3u);
  for (std::size_t k = 0; k < phi.size(); ++k) EXPECT_NEAR(phi[k] * v[k] / vg, 1.0, 1e-9) << k;
  const auto poly = results::testing::read_all(f, "/frames/frame_0001/interface");
  const auto x = results::testing::read_all(f, "/frames/frame_0001/position");
  const std::size_t n = poly.size() / 2;
  for (std::size_t i = 0; i < x.size() / 3; ++i) {
    const double r = std::hypot(x[3 * i], x[3 * i + 1]), z = x[3 * i + 2];
    bool in = false;
    for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
      const double xa = poly[2 * a], ya = poly[2 * a + 1], xb = poly[2 * b], yb = poly[2 * b + 1];
      if ((ya > z) != (yb > z) && r < (xb - xa) * (z - ya) / (yb - ya) + xa) in = !in;
    }
    EXPECT_TRUE(in) << "grain " << i;
  }
  H5Fclose(f);
}

}  // namespace
}  // namespace mushy::e2e
