// Axisymmetric runs end to end (thesis chapters 4 and 6): the orchestrator, the kinematic FEM in
// its axisymmetric mode and the DEM service's 3D scenes as real processes over the contract.
// What is checked is what the pieces must agree on: the DEM's revolved wall encloses the FEM's
// magnet volume, every grain stays inside the section the FEM reports, the stored orientation
// is a unit quaternion whose body z is the stored axis, the (r, z) distribution accounts for
// every grain and its volume, random packings give A = π/4, the same seed gives the same run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::link_exists;
using results::testing::number_attr;
using results::testing::read_all;
using results::testing::same_values;

const std::string kSmall3D = (kSource / "cases/tests/small_spheroids_3d.toml").string();

std::string frame(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "/frames/frame_%04d", k);
  return b;
}

// Even-odd test of the point against the closed polygon of n×2 coordinates.
bool inside(const std::vector<double>& poly, double x, double y) {
  const std::size_t n = poly.size() / 2;
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[2 * i], yi = poly[2 * i + 1], xj = poly[2 * j], yj = poly[2 * j + 1];
    if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
  }
  return in;
}

double grains_volume(const std::vector<double>& semi_axes) {
  double v = 0.0;
  for (std::size_t i = 0; i + 1 < semi_axes.size(); i += 2)
    v += 4.0 / 3.0 * std::numbers::pi * semi_axes[i] * semi_axes[i + 1] * semi_axes[i + 1];
  return v;
}

class SmallSpheroidRun : public ::testing::Test {
 protected:
  // One run for the suite. ctest starts each test in its own process, in parallel: the folder
  // is the process's, and goes with it.
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(scratch("axisym_small_" + std::to_string(::getpid())));
    const Outcome o = run("run " + kSmall3D + " --set run.output_dir=" + dir_->string());
    ASSERT_EQ(o.status, 0) << o.output;
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string h5() { return (*dir_ / "small_spheroids_3d/results.h5").string(); }
  static std::filesystem::path* dir_;
};
std::filesystem::path* SmallSpheroidRun::dir_ = nullptr;

// The DEM's solid fraction is Σ grain volume / its revolved wall's volume; the FEM reports the
// magnet volume by its own revolution (Pappus on the section). Their product must be the
// grains' volume at every increment, to round-off.
TEST_F(SmallSpheroidRun, TheRevolvedWallEnclosesTheFemMagnetVolume) {
  H5File f(h5());
  const double vg = grains_volume(read_all(f.id(), frame(0) + "/semi_axes"));
  const auto phi = read_all(f.id(), "/metrics/solid_fraction");
  const auto v = read_all(f.id(), "/metrics/magnet_volume");
  ASSERT_EQ(phi.size(), 4u);
  for (std::size_t k = 0; k < phi.size(); ++k) EXPECT_NEAR(phi[k] * v[k] / vg, 1.0, 1e-9) << k;
  EXPECT_NEAR(phi[0], 0.30, 1e-9);  // the packing fills the cylinder at the target
}

TEST_F(SmallSpheroidRun, EveryGrainStaysInsideTheReportedSection) {
  H5File f(h5());
  for (int k = 0; k < 3; ++k) {
    const auto poly = read_all(f.id(), frame(k) + "/interface");
    const auto x = read_all(f.id(), frame(k) + "/position");
    ASSERT_EQ(x.size(), 3u * 50u);
    for (std::size_t i = 0; i < 50; ++i) {
      const double rho = std::hypot(x[3 * i], x[3 * i + 1]);
      EXPECT_TRUE(inside(poly, rho, x[3 * i + 2])) << "frame " << k << " grain " << i;
    }
  }
}

// Orientation stored twice (issue 5): the quaternion is a unit one and turns body z (the
// symmetry axis) onto the stored axis; sin_phi is |sin| of the axis's angle to z.
TEST_F(SmallSpheroidRun, QuaternionAxisAndSinPhiAgree) {
  H5File f(h5());
  const auto q = read_all(f.id(), frame(2) + "/quaternion");
  const auto e = read_all(f.id(), frame(2) + "/axis");
  const auto s = read_all(f.id(), frame(2) + "/sin_phi");
  ASSERT_EQ(q.size(), 4u * 50u);
  double mean = 0.0;
  for (std::size_t i = 0; i < 50; ++i) {
    const double w = q[4 * i], x = q[4 * i + 1], y = q[4 * i + 2], z = q[4 * i + 3];
    EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-12) << i;
    EXPECT_NEAR(e[3 * i], 2.0 * (x * z + w * y), 1e-12) << i;
    EXPECT_NEAR(e[3 * i + 1], 2.0 * (y * z - w * x), 1e-12) << i;
    EXPECT_NEAR(e[3 * i + 2], 1.0 - 2.0 * (x * x + y * y), 1e-12) << i;
    EXPECT_NEAR(s[i], std::sqrt(std::max(0.0, 1.0 - e[3 * i + 2] * e[3 * i + 2])), 1e-12) << i;
    mean += s[i] / 50.0;
  }
  // A [4.26] is the mean of |sin φ| over the grains.
  EXPECT_NEAR(read_all(f.id(), "/metrics/alignment").back(), mean, 1e-12);
}

// The (r, z) distribution: counts add up to every grain, and the per-ring solid fractions times
// the ring volumes add up to the grains' volume (grains binned by centre).
TEST_F(SmallSpheroidRun, TheRzDistributionAccountsForEveryGrain) {
  H5File f(h5());
  const double vg = grains_volume(read_all(f.id(), frame(0) + "/semi_axes"));
  const auto count = read_all(f.id(), "/distribution/count");
  const auto sf = read_all(f.id(), "/distribution/solid_fraction");
  const auto bounds = read_all(f.id(), "/distribution/bounds");
  const std::size_t nr = 4, nz = 4, rows = count.size() / (nr * nz);
  ASSERT_EQ(rows, 3u);
  for (std::size_t k = 0; k < rows; ++k) {
    const double r1 = bounds[4 * k + 2], z0 = bounds[4 * k + 1], z1 = bounds[4 * k + 3];
    EXPECT_EQ(bounds[4 * k], 0.0);
    double n = 0.0, v = 0.0;
    for (std::size_t iz = 0; iz < nz; ++iz)
      for (std::size_t ir = 0; ir < nr; ++ir) {
        const std::size_t c = k * nr * nz + iz * nr + ir;
        n += count[c];
        const double ra = r1 * ir / nr, rb = r1 * (ir + 1) / nr;
        v += sf[c] * std::numbers::pi * (rb * rb - ra * ra) * (z1 - z0) / nz;
      }
    EXPECT_EQ(n, 50.0) << k;
    EXPECT_NEAR(v / vg, 1.0, 1e-9) << k;
  }
}

// grow-relax packs random orientations: A = E|sin φ| = π/4, with the standard deviation of
// |sin φ| for random axes √(2/3 − π²/16) = 0.223 over √n grains; allowed 4σ. The band must
// tell random from aligned: 50 grains give ±0.126, which holds the A this run reaches after its
// 25 % stroke at 7 of seeds 1–8 (0.81–0.88), so the packing is checked on 1000 grains in the
// same cylinder (±0.028; A over seeds 1–6 is 0.776–0.793, sd 0.006), and this run's stroke
// (seed 3: 0.869) must leave that band. At 50 grains the stroke's A itself strays by ~0.03:
// seed 6 ends at 0.812, inside the band, so the last check holds for this seed, not any.
TEST_F(SmallSpheroidRun, RandomPackingGivesPiOverFourAndUpsettingAlignsTheGrains) {
  const auto dir = scratch("axisym_random_packing_" + std::to_string(::getpid()));
  const Outcome o = run("run " + kSmall3D + " --set grains.count=1000" +
                        " --set stroke.final_reduction=0.1% --set stroke.increments=1" +
                        " --set 'output.frames_at=[\"0%\"]' --set run.output_dir=" + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  const double random =
      read_all(H5File((dir / "small_spheroids_3d/results.h5").string()).id(), "/metrics/alignment")
          .front();
  std::filesystem::remove_all(dir);
  const double sigma = std::sqrt(2.0 / 3.0 - std::numbers::pi * std::numbers::pi / 16.0);
  const double band = 4.0 * sigma / std::sqrt(1000.0);
  EXPECT_NEAR(random, std::numbers::pi / 4.0, band);
  // The thesis's chapter-4 finding: upsetting turns the major axes towards the dies' plane,
  // by more than a random packing's A can stray.
  H5File f(h5());
  const auto a = read_all(f.id(), "/metrics/alignment");
  EXPECT_GT(a.back(), a.front());
  EXPECT_GT(a.back(), std::numbers::pi / 4.0 + band);
  RecordProperty("random_alignment_1000", std::to_string(random));
  RecordProperty("alignment_after_stroke", std::to_string(a.back()));
}

TEST(Axisymmetric, SameSeedSameRunAnotherSeedAnother) {
  const auto a = scratch("axisym_seed_a"), b = scratch("axisym_seed_b"),
             c = scratch("axisym_seed_c");
  const std::string args = "run " + kSmall3D + " --set stroke.increments=1 --set run.output_dir=";
  ASSERT_EQ(run(args + a.string()).status, 0);
  ASSERT_EQ(run(args + b.string()).status, 0);
  ASSERT_EQ(run(args + c.string() + " --set run.seed=4").status, 0);
  H5File fa((a / "small_spheroids_3d/results.h5").string());
  H5File fb((b / "small_spheroids_3d/results.h5").string());
  H5File fc((c / "small_spheroids_3d/results.h5").string());
  const std::string last = "/frames/frame_0001";
  for (const char* d : {"/position", "/quaternion", "/velocity", "/omega"})
    EXPECT_TRUE(same_values(read_all(fa.id(), last + d), read_all(fb.id(), last + d))) << d;
  EXPECT_FALSE(
      same_values(read_all(fa.id(), last + "/position"), read_all(fc.id(), last + "/position")));
}

// Implicit two-way coupling redoes increments from in-memory checkpoints of the 3D scene; with
// a stiff liquid the capsule keeps the magnet's volume.
TEST(Axisymmetric, ImplicitTwoWayCouplingWithSpheroids) {
  const auto dir = scratch("axisym_implicit");
  const Outcome o =
      run("run " + kSmall3D + " --set run.mode=two-way-implicit --set stroke.increments=2" +
          " --set liquid.cavity_bulk_modulus=40000MPa --set run.output_dir=" + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  H5File f((dir / "small_spheroids_3d/results.h5").string());
  const auto conv = read_all(f.id(), "/metrics/coupling_converged");
  const auto it = read_all(f.id(), "/metrics/coupling_iterations");
  const auto v = read_all(f.id(), "/metrics/magnet_volume");
  ASSERT_EQ(conv.size(), 3u);
  for (std::size_t k = 1; k < conv.size(); ++k) {
    EXPECT_EQ(conv[k], 1.0) << k;
    EXPECT_GE(it[k], 2.0) << k;  // at least one redo from the saved state
    EXPECT_NEAR(v[k] / v[0], 1.0, 1e-3) << k;
  }
}

// The same with a pressure per interface segment: the wall force split by frustum, one pressure
// per segment of the meridian profile.
TEST(Axisymmetric, ImplicitCouplingWithSegmentPressures) {
  const auto dir = scratch("axisym_segments");
  const Outcome o =
      run("run " + kSmall3D + " --set run.mode=two-way-implicit --set stroke.increments=2" +
          " --set coupling.pressure=segments --set coupling.acceleration=iqn-ils" +
          " --set liquid.cavity_bulk_modulus=40000MPa --set run.output_dir=" + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  H5File f((dir / "small_spheroids_3d/results.h5").string());
  const auto conv = read_all(f.id(), "/metrics/coupling_converged");
  const auto v = read_all(f.id(), "/metrics/magnet_volume");
  ASSERT_EQ(conv.size(), 3u);
  for (std::size_t k = 1; k < conv.size(); ++k) {
    EXPECT_EQ(conv[k], 1.0) << k;
    EXPECT_NEAR(v[k] / v[0], 1.0, 1e-3) << k;
  }
  // One pressure per segment of the meridian profile (13 nodes with 6 per side of the whole
  // section: 12 segments), per increment; the stored interface says it is the profile.
  EXPECT_EQ(results::testing::dims_of(f.id(), "/coupling/pressure").back(), 12u);
  EXPECT_EQ(results::testing::dims_of(f.id(), "/interface/segments"),
            (std::vector<hsize_t>{12, 2}));
  EXPECT_EQ(results::testing::number_attr(f.id(), "/interface", "meridian"), 1.0);
}

// A results.h5 of protocol version 1 (no /interface@meridian: its axisymmetric rows were whole
// sections) replayed: the DEM refuses the interface by name and says what it expects.
TEST(Axisymmetric, AVersionOneInterfaceIsRefusedByName) {
  const auto recorded = scratch("axisym_v1"), replay = scratch("axisym_v1_replay");
  ASSERT_EQ(run("run " + kSmall3D + " --set stroke.increments=1 --set output.plots=false" +
                " --set run.output_dir=" + recorded.string())
                .status,
            0);
  const std::string h5 = (recorded / "small_spheroids_3d/results.h5").string();
  {
    H5File f(h5);
    EXPECT_EQ(number_attr(f.id(), "/interface", "meridian"), 1.0);
  }
  const hid_t f = H5Fopen(h5.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete_by_name(f, "/interface", "meridian", H5P_DEFAULT), 0);
  H5Fclose(f);
  const Outcome o =
      run("run " + kSmall3D + " --set stroke.increments=1 --set run.mode=replay" +
          " --set run.replay_from=" + h5 + " --set run.output_dir=" + replay.string());
  EXPECT_NE(o.status, 0) << o.output;
  for (const char* words : {"dem_setup.initial_interface", "whole section", "protocol version 1",
                            "InterfaceState.meridian = true"})
    EXPECT_NE(o.output.find(words), std::string::npos) << words << "\n" << o.output;
}

// Killed after increment 2, `mushy resume` continues from the 3D engine's state file and ends
// bit for bit where the uninterrupted run does.
TEST(Axisymmetric, KilledRunResumesToTheUninterruptedResult) {
  const auto whole = scratch("axisym_whole"), broken = scratch("axisym_broken");
  ASSERT_EQ(run("run " + kSmall3D + " --set run.output_dir=" + whole.string()).status, 0);
  const Outcome o = run("run " + kSmall3D + " --set run.output_dir=" + broken.string(),
                        "MUSHY_FAULT=dem_advance:3:kill");
  ASSERT_EQ(o.status, 1) << o.output;
  const Outcome r =
      run("resume " + (broken / "small_spheroids_3d").string() + " --set output.progress=true");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed after increment 2"), std::string::npos) << r.output;
  H5File a((whole / "small_spheroids_3d/results.h5").string());
  H5File b((broken / "small_spheroids_3d/results.h5").string());
  for (const char* series :
       {"/metrics/alignment", "/metrics/mean_interface_pressure", "/metrics/kinetic_energy",
        "/interface/coords", "/distribution/solid_fraction", "/frames/frame_0002/position",
        "/frames/frame_0002/quaternion", "/frames/frame_0002/omega"})
    EXPECT_TRUE(same_values(read_all(a.id(), series), read_all(b.id(), series))) << series;
}

// The chapter-6 billet through the service: spheres packed in the cylinder the orchestrator
// outlines, the dies moved, the liquid tetrahedra stored per frame.
TEST(Axisymmetric, BilletOfSpheresWithLiquidTetrahedra) {
  const auto dir = scratch("axisym_billet");
  const Outcome o =
      run("run " + (kSource / "cases/billet_spheres_3d.toml").string() +
          " --set grains.count=60 --set stroke.increments=2 --set stroke.final_reduction=10%" +
          " --set packing.max_steps=20000 --set packing.settle_steps=200" +
          " --set output.frames_at=[\"0%\",\"10%\"] --set output.progress=false" +
          " --set run.output_dir=" + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  H5File f((dir / "billet_spheres_3d/results.h5").string());
  const auto gap = read_all(f.id(), "/metrics/upper_die");
  EXPECT_NEAR(gap.back() / gap.front(), 0.9, 1e-12);
  const auto cells = read_all(f.id(), "/metrics/liquid_cells");
  EXPECT_GT(cells.back(), 60.0);  // about 5 tetrahedra per centre inside a packing
  // The packed state's cells are row 0 (the billet's volume against reduction starts at 0 %).
  EXPECT_GT(cells.front(), 60.0);
  EXPECT_GT(read_all(f.id(), "/metrics/billet_volume").front(), 0.0);
  for (int k = 0; k < 2; ++k) {
    const std::string g = frame(k) + "/liquid";
    ASSERT_TRUE(link_exists(f.id(), g + "/cells")) << g;
    const auto dims = results::testing::dims_of(f.id(), g + "/cells");
    ASSERT_EQ(dims.size(), 2u);
    EXPECT_EQ(dims[1], 4u);  // tetrahedra
    for (double v : read_all(f.id(), g + "/cells")) EXPECT_LT(v, 60.0);
    for (double s : read_all(f.id(), g + "/solid_fraction")) {
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, 1.0);
    }
  }
  EXPECT_GT(number_attr(f.id(), frame(1), "reduction"), 0.09);
}

TEST(Axisymmetric, ShapesAndModelsThatDoNotFitAreRefusedWithTheReason) {
  const auto dir = scratch("axisym_bad");
  const std::string base = "run " + kSmall3D + " --set run.output_dir=" + dir.string();
  Outcome o = run(base + " --set grains.shape=ellipse");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.output.find("allowed: spheroid, sphere"), std::string::npos) << o.output;
  o = run(base + " --set grains.shape=sphere");  // aspect ratio 1.67
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.output.find("grains.aspect_ratio = 1"), std::string::npos) << o.output;
  o = run(base + " --set liquid.model=cells");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.output.find("billet of spheres"), std::string::npos) << o.output;
  o = run(base + " --set packing.method=random-relax");
  EXPECT_NE(o.status, 0);
  EXPECT_NE(o.output.find("hcp-quench"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace mushy::e2e
