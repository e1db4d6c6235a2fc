// The shipped deal.II case runs through the orchestrator and both services, shortened.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/e2e/run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

// Σ over the cells of a stored half mesh of (cell area × weight(cell)), the quads split into two
// triangles (the shoelace formula, exact for straight edges).
template <class Weight>
double over_cells(hid_t f, const std::string& mesh, Weight weight) {
  const auto x = results::testing::read_all(f, mesh + "/coords");
  const auto c = results::testing::read_all(f, mesh + "/cells");
  double sum = 0.0;
  for (std::size_t e = 0; e < c.size() / 4; ++e) {
    double a2 = 0.0;
    for (int k = 0; k < 4; ++k) {
      const auto i = static_cast<std::size_t>(c[4 * e + k]);
      const auto j = static_cast<std::size_t>(c[4 * e + (k + 1) % 4]);
      a2 += x[2 * i] * x[2 * j + 1] - x[2 * j] * x[2 * i + 1];
    }
    sum += 0.5 * a2 * weight(e);
  }
  return sum;
}

// The shipped case, shortened to 60 grains and 10 % in 5 increments, through the orchestrator and
// both services. What results.h5 holds must be a capsule upsetting: the magnet cavity keeps its
// volume (the FEM's constraint, exact to round-off), the capsule's volume stays put, the dies
// push, and the die's power F v goes into the capsule's plastic work ∫ σ̄ ε̇̄ dV and the die
// friction (the cavity takes p dV/dt = 0 at constant volume).
TEST(DealiiCase, PlaneStrainCapsuleRunsShortened) {
  const auto dir = scratch("dealii_case_" + std::to_string(::getpid()));
  const Outcome o = run("run " + (kSource / "cases/plane_strain_capsule.toml").string() +
                        " --set run.output_dir=" + dir.string() +
                        " --set grains.count=60 --set stroke.final_reduction=10% "
                        "--set stroke.increments=5 --set output.progress=false");
  ASSERT_EQ(o.status, 0) << o.output;
  std::ifstream in(dir / "plane_strain_capsule/summary.txt");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("FEM dealii"), std::string::npos) << summary;
  EXPECT_NE(summary.find("completed"), std::string::npos) << summary;

  const auto h5 = dir / "plane_strain_capsule/results.h5";
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  using results::testing::read_all;
  const double t = 1e-3, v_die = 1e-3;  // thickness, die speed (the case's)
  const double magnet0 = 10e-3 * 10e-3 * t;
  const auto magnet = read_all(f, "/metrics/magnet_volume");
  const auto load = read_all(f, "/metrics/die_load");
  ASSERT_EQ(magnet.size(), 6u);
  ASSERT_EQ(load.size(), 6u);
  for (std::size_t k = 0; k < magnet.size(); ++k) {
    EXPECT_NEAR(magnet[k] / magnet0, 1.0, 1e-9) << "increment " << k;
    if (k > 0) {
      EXPECT_GT(load[k], 0.0) << "increment " << k;
    }
  }

  // The capsule (ζ = 50 %: as much capsule as magnet) from the stored meshes at 0 % and 10 %.
  // Its material loses ~g ε̄ (g = 1e-4: 3e-5 here), but the updated-Lagrangian mesh motion is
  // first order in the FEM's step: +2.0e-3 with the case's 1 % steps, +1.0e-3 with 0.5 %
  // (measured). The bound holds that drift where it is; tighter needs a better mesh update.
  const std::string m0 = "/fem/mesh_0000", m5 = "/fem/mesh_0005";
  const double v0 = 2 * t * over_cells(f, m0, [](std::size_t) { return 1.0; });
  const double v5 = 2 * t * over_cells(f, m5, [](std::size_t) { return 1.0; });
  EXPECT_NEAR(v0 / magnet0, 1.0, 1e-9);  // the 2.07 mm wall, meshed
  EXPECT_NEAR(v5 / v0, 1.0, 5e-3);

  // Power at 10 %: F v against Σ σ̄ ε̇̄ dV from the cell means of the last mesh. Friction is not
  // reported; it is small here (without it the load at 10 % is 0.13 % lower). The cell means,
  // and σ̄ ε̇̄ in the near-rigid cells below the cut-off rate, overstate the plastic work a little
  // (+0.2 % without friction at 10 %; +6 % at 2 %, where most of the capsule is near-rigid).
  const auto sigma = read_all(f, m5 + "/flow_stress");
  const auto rate = read_all(f, m5 + "/strain_rate");
  const double plastic =
      2 * t * over_cells(f, m5, [&](std::size_t e) { return sigma[e] * rate[e]; });
  const double die = load.back() * v_die;
  EXPECT_NEAR(plastic / die, 1.0, 0.01) << "die " << die << " W, plastic " << plastic << " W";
  RecordProperty("capsule_volume_change", std::to_string(v5 / v0 - 1));
  RecordProperty("die_power_W", std::to_string(die));
  RecordProperty("plastic_power_W", std::to_string(plastic));
  H5Fclose(f);
  std::filesystem::remove_all(dir);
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

// The thesis's extremes of ch. 3 in the deal.II capsule, shortened (the small capsule: 40
// grains, 4 increments to 20 %): the thinnest wall, zeta = 20 %, at the tallest and the flattest
// magnet, xi = 3 and 0.33 (geometry.magnet_aspect_ratio, at the case's 2 mm x 2 mm area), with
// concave and convex dies. Each runs, and the magnet keeps the stated area to round-off at every
// increment: the resized magnet is what the FEM, the DEM and the results hold.
TEST(DealiiCase, ThinnestWallsAtTheAspectRatioExtremesRunAndHoldTheMagnet) {
  struct Extreme {
    std::string name, sets;
  };
  for (const Extreme& e :
       {Extreme{"xi3_plus5", " --set geometry.magnet_aspect_ratio=3 --set fem.die_angle=5deg"},
        Extreme{"xi033_minus2",
                " --set geometry.magnet_aspect_ratio=0.33 --set fem.die_angle=-2deg"}}) {
    SCOPED_TRACE(e.name);
    const auto dir = scratch("dealii_thin_" + e.name + "_" + std::to_string(::getpid()));
    const Outcome o = run("run " + (kSource / "cases/tests/small_capsule.toml").string() +
                          " --set run.output_dir=" + dir.string() +
                          " --set fem.backend=dealii --set fem.capsule_volume_rate=20%" + e.sets);
    ASSERT_EQ(o.status, 0) << o.output;
    const auto h5 = dir / "small_capsule/results.h5";
    const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_EQ(results::testing::string_attr(f, "/", "status"), "completed");
    const auto magnet = results::testing::read_all(f, "/metrics/magnet_volume");
    const auto load = results::testing::read_all(f, "/metrics/die_load");
    ASSERT_EQ(magnet.size(), 5u);
    const double v0 = 2e-3 * 2e-3 * 1e-3;  // the stated 2 mm x 2 mm, 1 mm thick
    for (std::size_t k = 0; k < magnet.size(); ++k) {
      EXPECT_NEAR(magnet[k] / v0, 1.0, 1e-9) << "increment " << k;
      if (k > 0) {
        EXPECT_GT(load[k], 0.0) << "increment " << k;
      }
    }
    RecordProperty(e.name + "_magnet_volume_change", std::to_string(magnet.back() / v0 - 1));
    H5Fclose(f);
    std::filesystem::remove_all(dir);
  }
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
