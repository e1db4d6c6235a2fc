// Stability at the extremes (issue 14): each extreme of the small capsule either runs with finite,
// bounded results, or is refused before anything starts with an error naming the key and what is
// allowed, or stops with a named error that keeps the finished increments in results.h5. The
// table and what each row measured: docs/accuracy.md, "Stability at the extremes".
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::number_attr;
using results::testing::read_all;
using results::testing::string_attr;

const std::string kSmall = (kSource / "cases/tests/small_capsule.toml").string();
constexpr double kMaxOverlap = 0.5;  // time.max_overlap's default, of the minor semi-axis

struct Finished {
  Outcome out;
  std::filesystem::path dir;  // the run's own folder (results.h5, summary.txt)
};

// The small capsule (40 grains, 4 increments to 20 %) with `sets`, in a folder of this test and
// process (ctest runs the tests of one binary in parallel processes).
Finished small(const std::string& name, const std::string& sets) {
  const auto out = scratch("extremes_" + name + "_" + std::to_string(::getpid()));
  Finished r;
  r.out = run("run " + kSmall + " --set run.output_dir=" + out.string() + sets);
  r.dir = out / "small_capsule";
  return r;
}

std::string results_h5(const Finished& r) {
  return (r.dir / "results.h5").string();
}

bool in_unit_interval(double v) {
  return v >= 0.0 && v <= 1.0;
}

// A completed run's bounds, increment by increment: A and the cropped A in [0, 1], the largest
// overlap below time.max_overlap, energies and the interface pressure finite and >= 0, each
// increment stepped; the packing converged with every grain inside the cavity.
void expect_bounded(const Finished& r, std::size_t increments = 4) {
  ASSERT_EQ(r.out.status, 0) << r.out.output;
  H5File h5(results_h5(r));
  EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
  const auto series = [&](const char* name) {
    return read_all(h5.id(), std::string("/metrics/") + name);
  };
  const auto a = series("alignment"), crop = series("alignment_cropped"),
             overlap = series("max_overlap"), ek = series("kinetic_energy"),
             ee = series("elastic_energy"), p = series("mean_interface_pressure"),
             steps = series("dem_steps");
  ASSERT_EQ(a.size(), increments + 1);
  EXPECT_TRUE(in_unit_interval(a[0])) << a[0];
  EXPECT_TRUE(overlap[0] >= 0.0 && overlap[0] < kMaxOverlap) << overlap[0];
  for (std::size_t k = 1; k < a.size(); ++k) {
    SCOPED_TRACE("increment " + std::to_string(k));
    EXPECT_TRUE(in_unit_interval(a[k])) << a[k];
    EXPECT_TRUE(std::isnan(crop[k]) || in_unit_interval(crop[k])) << crop[k];
    EXPECT_TRUE(overlap[k] >= 0.0 && overlap[k] < kMaxOverlap) << overlap[k];
    EXPECT_TRUE(std::isfinite(ek[k]) && ek[k] >= 0.0) << ek[k];
    EXPECT_TRUE(std::isfinite(ee[k]) && ee[k] >= 0.0) << ee[k];
    EXPECT_TRUE(std::isfinite(p[k]) && p[k] >= 0.0) << p[k];
    EXPECT_GT(steps[k], 0.0);
  }
  EXPECT_EQ(number_attr(h5.id(), "/setup/packing", "converged"), 1.0);
  // Every packed centre inside the cavity's bounding box (the small capsule's is a rectangle).
  const auto itf = read_all(h5.id(), "/frames/frame_0000/interface");
  const auto pos = read_all(h5.id(), "/frames/frame_0000/position");
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i + 1 < itf.size(); i += 2) {
    x0 = std::min(x0, itf[i]), x1 = std::max(x1, itf[i]);
    y0 = std::min(y0, itf[i + 1]), y1 = std::max(y1, itf[i + 1]);
  }
  for (std::size_t i = 0; i + 1 < pos.size(); i += 2)
    EXPECT_TRUE(pos[i] > x0 && pos[i] < x1 && pos[i + 1] > y0 && pos[i + 1] < y1)
        << "grain " << i / 2 << " packed outside the cavity";
}

// A run that stops with a named error: exit 1, the message and the file's status name it, and
// results.h5 keeps the packing and the finished increments.
void expect_named_failure(const Finished& r, const std::vector<std::string>& parts) {
  ASSERT_EQ(r.out.status, 1) << r.out.output;
  H5File h5(results_h5(r));
  const std::string status = string_attr(h5.id(), "/", "status");
  EXPECT_EQ(status.rfind("failed: ", 0), 0u) << status;
  for (const std::string& part : parts) {
    EXPECT_NE(r.out.output.find(part), std::string::npos) << part << " in:\n" << r.out.output;
    EXPECT_NE(status.find(part), std::string::npos) << part << " in:\n" << status;
  }
}

// A case refused by validation before anything starts: exit 2, the key and the allowed range.
void expect_refused(const Finished& r, const std::string& message) {
  EXPECT_EQ(r.out.status, 2) << r.out.output;
  EXPECT_NE(r.out.output.find(message), std::string::npos) << message << " in:\n" << r.out.output;
  EXPECT_FALSE(std::filesystem::exists(r.dir / "results.h5"));
}

std::string g17(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// ---------------------------------------------------------------- runs that stay bounded

struct Extreme {
  const char* name;
  const char* sets;
};

class Bounded : public ::testing::TestWithParam<Extreme> {};

TEST_P(Bounded, RunsWithFiniteBoundedResults) {
  const Finished r = small(GetParam().name, GetParam().sets);
  expect_bounded(r);
}

std::string extreme_name(const ::testing::TestParamInfo<Extreme>& info) {
  return info.param.name;
}

// Packing: the thesis's densest (87 %), 90 %, nearly round and long grains.
INSTANTIATE_TEST_SUITE_P(Packing, Bounded,
                         ::testing::Values(Extreme{"psi87", " --set grains.solid_fraction=87%"},
                                           Extreme{"psi90", " --set grains.solid_fraction=90%"},
                                           Extreme{"alpha1_01", " --set grains.aspect_ratio=1.01"},
                                           Extreme{"alpha2_9", " --set grains.aspect_ratio=2.9"},
                                           Extreme{"alpha5", " --set grains.aspect_ratio=5"}),
                         extreme_name);

INSTANTIATE_TEST_SUITE_P(
    Friction, Bounded,
    ::testing::Values(Extreme{"mu0", " --set contact.friction=0 --set contact.wall_friction=0"},
                      Extreme{"mu1", " --set contact.friction=1 --set contact.wall_friction=1"}),
    extreme_name);

// 1e-6 and 1e3 Pa s at the case's mass scaling (the stiff drag: LiquidTooStiff... below).
INSTANTIATE_TEST_SUITE_P(
    Liquid, Bounded,
    ::testing::Values(Extreme{"eta1e_6", " --set liquid.viscosity=\"1e-3 mPa*s\""},
                      Extreme{"eta1e3", " --set liquid.viscosity=\"1e6 mPa*s\""}),
    extreme_name);

INSTANTIATE_TEST_SUITE_P(
    Speed, Bounded,
    ::testing::Values(Extreme{"v100", " --set stroke.die_speed=\"100 mm/s\""},
                      // 0.01 mm/s at mass scaling 1e12: the steps of 2 mm/s at the case's 1e8.
                      Extreme{"v0_01",
                              " --set stroke.die_speed=\"0.01 mm/s\" "
                              "--set time.mass_scaling=1e12"},
                      Extreme{"reduction70", " --set stroke.final_reduction=70%"}),
    extreme_name);

INSTANTIATE_TEST_SUITE_P(Size, Bounded, ::testing::Values(Extreme{"n10", " --set grains.count=10"}),
                         extreme_name);

// The deal.II capsule: the coarsest mesh it accepts here (one element across the half-width,
// 1.414 mm) and a fine one; die friction factor 0 and 1; die angles -5 and +5 deg.
INSTANTIATE_TEST_SUITE_P(
    Fem, Bounded,
    ::testing::Values(
        Extreme{"coarsest_mesh", " --set fem.backend=dealii --set fem.element_size=\"1.414 mm\""},
        Extreme{"fine_mesh", " --set fem.backend=dealii --set fem.element_size=\"0.1 mm\""},
        Extreme{"die_friction0", " --set fem.backend=dealii --set fem.die_friction=0"},
        Extreme{"die_friction1", " --set fem.backend=dealii --set fem.die_friction=1"}),
    extreme_name);

// Magnet aspect ratio h/w = 1/3 and 3 at the same area (4 mm^2), both backends; die angles.
INSTANTIATE_TEST_SUITE_P(
    Geometry, Bounded,
    ::testing::Values(
        Extreme{"die_angle_minus5", " --set fem.backend=dealii --set fem.die_angle=-5deg"},
        Extreme{"die_angle_plus5", " --set fem.backend=dealii --set fem.die_angle=5deg"},
        Extreme{"flat_magnet",
                " --set geometry.magnet_width=\"3.464 mm\" "
                "--set geometry.magnet_height=\"1.155 mm\""},
        Extreme{"tall_magnet",
                " --set geometry.magnet_width=\"1.155 mm\" "
                "--set geometry.magnet_height=\"3.464 mm\""},
        Extreme{"flat_magnet_dealii",
                " --set fem.backend=dealii "
                "--set geometry.magnet_width=\"3.464 mm\" "
                "--set geometry.magnet_height=\"1.155 mm\""},
        Extreme{"tall_magnet_dealii",
                " --set fem.backend=dealii "
                "--set geometry.magnet_width=\"1.155 mm\" "
                "--set geometry.magnet_height=\"3.464 mm\""}),
    extreme_name);

// ---------------------------------------------------------------- the time step

// A grain with many contacts (psi = 85 %) at 0.95 of the critical step: the bound is that of one
// contact, so the run stays bounded by what the overlap check and the energies show (kinetic
// below elastic energy in every increment: measured at most 0.1 of it, 0.011 at safety 0.3),
// while 1.05 of it is refused at set-up naming time.time_step and the critical step.
TEST(Extremes, TimeStepAtTheCriticalOne) {
  const Finished below = small("dt095", " --set grains.solid_fraction=85% --set time.safety=0.95");
  expect_bounded(below);
  H5File h5(results_h5(below));
  const auto ek = read_all(h5.id(), "/metrics/kinetic_energy");
  const auto ee = read_all(h5.id(), "/metrics/elastic_energy");
  for (std::size_t k = 1; k < ek.size(); ++k) EXPECT_LT(ek[k], ee[k]) << "increment " << k;
  const double critical = number_attr(h5.id(), "/setup/packing", "critical_time_step");
  ASSERT_GT(critical, 0.0);

  const Finished above = small("dt105", " --set grains.solid_fraction=85% --set time.time_step=\"" +
                                            g17(1.05 * critical) + " s\"");
  expect_named_failure(above, {"time.time_step = ", "exceeds the critical time step"});
  H5File h5a(results_h5(above));
  EXPECT_FALSE(results::testing::link_exists(h5a.id(), "/metrics/increment"));  // before packing

  expect_refused(small("safety105", " --set time.safety=1.05"),
                 "time.safety = 1.05: must be in (0, 1]");
}

// ---------------------------------------------------------------- the liquid

// A drag so stiff that the explicit step could not resolve it: 1e6 Pa s with real masses (mass
// scaling 1; the DEM clock 1e4 times faster keeps the steps few). It used to blow the packing up
// into a non-finite grid (an INTERNAL "cannot create std::vector larger than max_size()"); the
// drag is now a dashpot in the critical step, which it shortens, and the run stays bounded.
TEST(Extremes, LiquidTooStiffForTheStepShortensTheStep) {
  const std::string real = " --set time.mass_scaling=1 --set time.time_scaling=1e4";
  const Finished thin = small("drag_reference", real);
  expect_bounded(thin);
  const Finished stiff = small("drag_stiff", real + " --set liquid.viscosity=\"1e9 mPa*s\"");
  expect_bounded(stiff);
  H5File a(results_h5(thin)), b(results_h5(stiff));
  const double springs = number_attr(a.id(), "/setup/packing", "critical_time_step");
  const double with_drag = number_attr(b.id(), "/setup/packing", "critical_time_step");
  // The lightest grain's drag rate c_max / m is about 19 times the contacts' frequency here.
  EXPECT_LT(with_drag, springs / 5) << springs << " s without the drag";
}

// ---------------------------------------------------------------- speed

// A die so slow that an increment would need more steps than any run takes (the slowest die
// speed the schema takes, 1e-6 mm/s: 1.6e10 steps an increment here) is refused at that
// increment with the budget named, not left to run for years.
TEST(Extremes, AnIncrementBeyondTheStepBudgetIsANamedError) {
  const Finished r = small("v_budget", " --set stroke.die_speed=\"1e-6 mm/s\"");
  expect_named_failure(r, {"increment 1", "steps per increment", "stroke.die_speed"});
  H5File h5(results_h5(r));
  EXPECT_EQ(read_all(h5.id(), "/metrics/increment").size(), 1u);  // the packing is kept
}

// ---------------------------------------------------------------- FEM

TEST(Extremes, AMeshCoarserThanTheCapsuleIsRefusedNamingTheLimit) {
  const Finished r =
      small("mesh_too_coarse", " --set fem.backend=dealii --set fem.element_size=\"2 mm\"");
  expect_named_failure(r, {"fem.element_size = 2 mm is not allowed", "at most 1.414"});
}

// Friction factor 0 and 1 bracket the die load: more friction, more load at the end.
TEST(Extremes, DieFrictionFactorBracketsTheLoad) {
  const std::string dealii = " --set fem.backend=dealii --set fem.die_friction=";
  const Finished r0 = small("friction_load0", dealii + "0");
  const Finished r1 = small("friction_load1", dealii + "1");
  ASSERT_EQ(r0.out.status, 0) << r0.out.output;
  ASSERT_EQ(r1.out.status, 0) << r1.out.output;
  H5File a(results_h5(r0)), b(results_h5(r1));
  const auto l0 = read_all(a.id(), "/metrics/die_load"), l1 = read_all(b.id(), "/metrics/die_load");
  ASSERT_EQ(l0.size(), 5u);
  ASSERT_EQ(l1.size(), 5u);
  for (std::size_t k = 1; k < l0.size(); ++k) {
    EXPECT_TRUE(std::isfinite(l0[k]) && l0[k] > 0.0) << k;
    EXPECT_TRUE(std::isfinite(l1[k]) && l1[k] > 0.0) << k;
  }
  // Measured 145.5 N against 143.0 N (+1.8 %) with the wall's 2 elements across, +3.2 % at
  // 0.1 mm; one element through the 0.41 mm wall (before the initial mesh's floor) gave +17 %.
  EXPECT_GT(l1.back(), 1.01 * l0.back());
}

// ---------------------------------------------------------------- coupling

// Two-way implicit over the liquid's bulk modulus from 1e6 to 1e16 Pa: every increment
// converged, the pressure finite; at 1e16 Pa the stiff limit, the FEM's holding pressure
// (the kinematic backend's 20 MPa) within 1 %.
class Coupling : public ::testing::TestWithParam<double> {};

TEST_P(Coupling, ConvergesOverTheBulkModulus) {
  const double k_mpa = GetParam();
  char sets[160];
  std::snprintf(sets, sizeof sets,
                " --set run.mode=two-way-implicit --set liquid.cavity_bulk_modulus=%gMPa", k_mpa);
  const Finished r =
      small("coupling_K" + std::to_string(static_cast<int>(std::log10(k_mpa))), sets);
  expect_bounded(r);
  H5File h5(results_h5(r));
  const auto converged = read_all(h5.id(), "/metrics/coupling_converged");
  const auto p = read_all(h5.id(), "/metrics/coupling_pressure");
  for (std::size_t k = 1; k < converged.size(); ++k) {
    EXPECT_EQ(converged[k], 1.0) << "increment " << k;
    EXPECT_TRUE(std::isfinite(p[k])) << "increment " << k;
    if (k_mpa >= 1e10) {
      EXPECT_NEAR(p[k], 20e6, 0.2e6) << "increment " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BulkModulus, Coupling, ::testing::Values(1.0, 1e4, 1e10),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "K1e" + std::to_string(static_cast<int>(std::log10(info.param))) +
                                  "MPa";
                         });

// A tolerance of 1e-8 is below what the DEM's pressure repeats to (its residual stalls near
// 4e-8 at 1e16 Pa): the increment stops with its residual history, the file keeps the packing.
TEST(Extremes, ATighterCouplingToleranceThanTheDemResolvesIsANamedError) {
  const Finished r =
      small("coupling_tol1e_8",
            " --set run.mode=two-way-implicit --set liquid.cavity_bulk_modulus=1e10MPa "
            "--set coupling.pressure_tolerance=1e-8 "
            "--set coupling.pressure_abs_tolerance=0MPa");
  expect_named_failure(r, {"increment 1: the implicit coupling did not converge in 30 iterates",
                           "coupling.on_no_convergence"});
  EXPECT_NE(r.out.output.find("every finished increment is in"), std::string::npos);
  H5File h5(results_h5(r));
  EXPECT_EQ(read_all(h5.id(), "/metrics/increment").size(), 1u);
}

// ---------------------------------------------------------------- label long

// psi = 87 % with 300 grains (500 in cases/plane_strain_capsule_kinematic.toml): the relaxation
// pushed 22 grains out of the cavity (docs/accuracy.md: the corners and another path); out of
// contact, the packing looked converged with almost no overlap, and
// the stroke stopped at its first step with a grain "3.7 minor semi-axes into the wall". The
// packing is now checked: refused at set-up, naming the keys, before any increment.
TEST(ExtremesLong, ADensePackingThatPushesGrainsOutIsRefusedNamingTheKeys) {
  const Finished r = small("psi87_300",
                           " --set grains.solid_fraction=87% --set grains.count=300 "
                           "--set stroke.increments=1 --set stroke.final_reduction=1% "
                           "--set output.frames_at=[0%]");
  expect_named_failure(r, {"NUMERICAL: packing: ", "grains ended outside the cavity",
                           "grains.solid_fraction = 87 %", "grains.count = 300"});
  H5File h5(results_h5(r));
  EXPECT_FALSE(results::testing::link_exists(h5.id(), "/metrics/increment"));
}

}  // namespace
}  // namespace mushy::e2e
