// The HDF5 file of a synthetic run, read back with the plain C API: every dataset's shape and
// values, the status attribute, crash safety and the input checks.
#include "orchestrator/results/results_writer.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "tests/results/h5_read.h"
#include "tests/results/results_writer_fixture.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

const char* const kMetricNames[] = {"increment",
                                    "time",
                                    "reduction",
                                    "alignment",
                                    "alignment_cropped",
                                    "crop_loss",
                                    "magnet_pressure",
                                    "die_load",
                                    "magnet_volume",
                                    "mesh_quality",
                                    "remeshes",
                                    "mean_interface_pressure",
                                    "interface_force",
                                    "kinetic_energy",
                                    "elastic_energy",
                                    "energy_ratio",
                                    "inertial_number",
                                    "contacts",
                                    "wall_contacts",
                                    "max_overlap",
                                    "mean_overlap",
                                    "contact_failures",
                                    "drag_guard_hits",
                                    "dem_steps",
                                    "solid_fraction",
                                    "wall_fem",
                                    "wall_dem",
                                    "wall_transport",
                                    "wall_total",
                                    "dem_time_neighbour",
                                    "dem_time_contact",
                                    "dem_time_liquid",
                                    "dem_time_integrate",
                                    "dem_time",
                                    "liquid_cells",
                                    "liquid_active_cells",
                                    "liquid_free_surface_cells",
                                    "liquid_volume",
                                    "billet_volume",
                                    "liquid_mean_pressure",
                                    "liquid_max_pressure",
                                    "liquid_rebuilds",
                                    "dem_time_triangulation",
                                    "dem_time_pressure"};

const char* const kLiquidSeries[] = {
    "liquid_cells",        "liquid_active_cells", "liquid_free_surface_cells",
    "liquid_volume",       "billet_volume",       "liquid_mean_pressure",
    "liquid_max_pressure", "liquid_rebuilds",     "dem_time_triangulation",
    "dem_time_pressure"};

TEST_F(ResultsWriterTest, RootAttributesCaseAndOverrides) {
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/", "run_name"), "synthetic");
  EXPECT_EQ(string_attr(f.id(), "/", "mode"), "one-way");
  EXPECT_EQ(string_attr(f.id(), "/", "fem_backend"), "kinematic");
  EXPECT_EQ(string_attr(f.id(), "/", "dem_backend"), "ellipse-2d");
  EXPECT_EQ(string_attr(f.id(), "/", "software_version"), "0.1.0-test");
  EXPECT_EQ(string_attr(f.id(), "/", "status"), "completed");
  EXPECT_EQ(number_attr(f.id(), "/", "seed"), 42.0);
  EXPECT_EQ(number_attr(f.id(), "/", "increments"), 6.0);
  const std::string created = string_attr(f.id(), "/", "created");
  ASSERT_EQ(created.size(), 20u) << created;  // 2024-01-02T03:04:05Z
  EXPECT_EQ(created[10], 'T');
  EXPECT_EQ(created.back(), 'Z');
  EXPECT_EQ(strings(f.id(), "/case").at(0), run_info().case_text);
  EXPECT_EQ(strings(f.id(), "/case_resolved").at(0), run_info().resolved_case);
  EXPECT_EQ(strings(f.id(), "/overrides"), run_info().overrides);
}

TEST_F(ResultsWriterTest, PackingReportAttributes) {
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_EQ(number_attr(f.id(), "/setup/packing", "steps"), 12345.0);
  EXPECT_DOUBLE_EQ(number_attr(f.id(), "/setup/packing", "wall_time"), 1.5);
  EXPECT_DOUBLE_EQ(number_attr(f.id(), "/setup/packing", "alignment"), 0.6);
  EXPECT_DOUBLE_EQ(number_attr(f.id(), "/setup/packing", "critical_time_step"), 3e-7);
  EXPECT_EQ(number_attr(f.id(), "/setup/packing", "converged"), 1.0);
  EXPECT_EQ(number_attr(f.id(), "/setup", "grain_count"), kGrains);
}

// What the services echoed they took (SetupReply.parameters): one string attribute per key.
TEST_F(ResultsWriterTest, SetupParametersHoldEachServicesEcho) {
  mushy::v1::SetupReply fem = fem_setup(run_), dem = dem_setup(run_);
  auto* p = dem.add_parameters();
  p->set_key("contact.friction");
  p->set_value("0.2");
  p = fem.add_parameters();
  p->set_key("fem.backend");
  p->set_value("kinematic");
  {
    ResultsWriter w(h5_, run_info());
    w.write_setup(fem, dem);
    w.set_status("completed");
  }
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/setup/parameters/dem", "contact.friction"), "0.2");
  EXPECT_EQ(string_attr(f.id(), "/setup/parameters/fem", "fem.backend"), "kinematic");
}

// Services that echo nothing (or no FEM at all): no parameters group.
TEST_F(ResultsWriterTest, NoEchoMeansNoParametersGroup) {
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_TRUE(link_exists(f.id(), "/setup"));
  EXPECT_FALSE(link_exists(f.id(), "/setup/parameters"));
}

TEST_F(ResultsWriterTest, EveryMetricHasOneRowPerIncrementPlusThePackedState) {
  write_run(h5_, run_);
  H5File f(h5_);
  const hsize_t rows = run_.increments + 1;
  for (const char* name : kMetricNames) {
    const std::string path = std::string("/metrics/") + name;
    ASSERT_TRUE(link_exists(f.id(), path)) << path;
    EXPECT_EQ(dims_of(f.id(), path), Dims{rows}) << path;
    EXPECT_EQ(type_class(f.id(), path), H5T_FLOAT) << path;
  }
}

TEST_F(ResultsWriterTest, MetricValuesFollowTheMessages) {
  write_run(h5_, run_);
  H5File f(h5_);
  const auto inc = read_all(f.id(), "/metrics/increment");
  const auto red = read_all(f.id(), "/metrics/reduction");
  const auto a = read_all(f.id(), "/metrics/alignment");
  const auto ac = read_all(f.id(), "/metrics/alignment_cropped");
  const auto c = read_all(f.id(), "/metrics/crop_loss");
  const auto pm = read_all(f.id(), "/metrics/magnet_pressure");
  const auto load = read_all(f.id(), "/metrics/die_load");
  const auto pi = read_all(f.id(), "/metrics/mean_interface_pressure");
  const auto contacts = read_all(f.id(), "/metrics/contacts");
  const auto steps = read_all(f.id(), "/metrics/dem_steps");
  const auto wall_total = read_all(f.id(), "/metrics/wall_total");
  const auto liquid = read_all(f.id(), "/metrics/dem_time_liquid");
  const auto sf = read_all(f.id(), "/metrics/solid_fraction");

  // Row 0: the packed state; only what the packing reports is set.
  EXPECT_EQ(inc[0], 0.0);
  EXPECT_EQ(red[0], 0.0);
  EXPECT_DOUBLE_EQ(a[0], 0.6);
  EXPECT_TRUE(std::isnan(ac[0]));
  EXPECT_TRUE(std::isnan(c[0]));
  EXPECT_TRUE(std::isnan(pm[0]));  // the FEM gave no pressure at setup
  EXPECT_TRUE(std::isnan(contacts[0]));
  EXPECT_EQ(steps[0], 12345.0);
  EXPECT_DOUBLE_EQ(sf[0], 0.7);
  for (int k = 1; k <= run_.increments; ++k) {
    EXPECT_EQ(inc[k], k);
    EXPECT_DOUBLE_EQ(red[k], reduction(run_, k));
    EXPECT_DOUBLE_EQ(a[k], alignment(run_, k));
    EXPECT_DOUBLE_EQ(ac[k], alignment(run_, k) + 0.01);
    EXPECT_DOUBLE_EQ(c[k], 0.02 * k);
    EXPECT_DOUBLE_EQ(pm[k], 2e6 * k);
    EXPECT_TRUE(std::isnan(load[k])) << "no die load given: NaN";
    EXPECT_DOUBLE_EQ(pi[k], 1e6 * (1 + k));
    EXPECT_EQ(contacts[k], 100 + k);
    EXPECT_EQ(steps[k], 1000 * k);
    EXPECT_DOUBLE_EQ(wall_total[k], 0.36 * k);
    EXPECT_DOUBLE_EQ(liquid[k], 0.03 * k);
    EXPECT_DOUBLE_EQ(sf[k], 0.7 + 0.001 * k);
  }
}

TEST_F(ResultsWriterTest, EverySeriesHoldsItsMessageFieldAtEveryIncrement) {
  write_run(h5_, run_);
  H5File f(h5_);
  using Get = std::function<double(int)>;
  auto rep = [this](auto field) {
    return Get([=, this](int k) { return field(report(run_, k)); });
  };
  auto ifc = [this](auto field) {
    return Get([=, this](int k) { return field(interface(run_, k)); });
  };
  auto wall = [](auto field) { return Get([=](int k) { return field(times(k)); }); };
  using R = mushy::v1::DemReport;
  using I = mushy::v1::InterfaceState;
  const std::map<std::string, Get> expected = {
      {"increment", [](int k) { return k; }},
      {"time", ifc([](const I& i) { return i.time(); })},
      {"reduction", ifc([](const I& i) { return i.reduction(); })},
      {"alignment", rep([](const R& r) { return r.alignment(); })},
      {"alignment_cropped", rep([](const R& r) { return r.alignment_cropped(); })},
      {"crop_loss", rep([](const R& r) { return r.crop_loss(); })},
      {"magnet_pressure", ifc([](const I& i) { return i.magnet_pressure(); })},
      {"magnet_volume", ifc([](const I& i) { return i.magnet_volume(); })},
      {"upper_die", ifc([](const I& i) { return i.upper_die(); })},
      {"lower_die", ifc([](const I& i) { return i.lower_die(); })},
      {"mesh_quality", ifc([](const I& i) { return i.mesh_quality(); })},
      {"mean_interface_pressure", rep([](const R& r) { return r.mean_interface_pressure(); })},
      {"interface_force", rep([](const R& r) { return r.interface_force(); })},
      {"kinetic_energy", rep([](const R& r) { return r.kinetic_energy(); })},
      {"elastic_energy", rep([](const R& r) { return r.elastic_energy(); })},
      {"energy_ratio", rep([](const R& r) { return r.energy_ratio(); })},
      {"inertial_number", rep([](const R& r) { return r.inertial_number(); })},
      {"contacts", rep([](const R& r) { return r.contacts(); })},
      {"wall_contacts", rep([](const R& r) { return r.wall_contacts(); })},
      {"max_overlap", rep([](const R& r) { return r.max_overlap(); })},
      {"mean_overlap", rep([](const R& r) { return r.mean_overlap(); })},
      {"contact_failures", rep([](const R& r) { return r.contact_failures(); })},
      {"contact_evaluations", rep([](const R& r) { return r.contact_evaluations(); })},
      {"drag_guard_hits", rep([](const R& r) { return r.drag_guard_hits(); })},
      {"dem_steps", rep([](const R& r) { return r.steps(); })},
      {"dem_time_step", rep([](const R& r) { return r.time_step(); })},
      {"solid_fraction", rep([](const R& r) { return r.solid_fraction(); })},
      {"wall_fem", wall([](const IncrementTimes& t) { return t.fem; })},
      {"wall_dem", wall([](const IncrementTimes& t) { return t.dem; })},
      {"wall_transport", wall([](const IncrementTimes& t) { return t.transport; })},
      {"wall_total", wall([](const IncrementTimes& t) { return t.total; })},
      {"dem_time_neighbour", rep([](const R& r) { return r.timings().neighbour(); })},
      {"dem_time_contact", rep([](const R& r) { return r.timings().contact(); })},
      {"dem_time_liquid", rep([](const R& r) { return r.timings().liquid(); })},
      {"dem_time_integrate", rep([](const R& r) { return r.timings().integrate(); })},
      {"dem_time_total", rep([](const R& r) { return r.timings().total(); })},
      {"dem_time", rep([](const R& r) { return r.time(); })},
  };
  for (const auto& [name, get] : expected) {
    const auto v = read_all(f.id(), "/metrics/" + name);
    ASSERT_EQ(v.size(), size_t(run_.increments + 1)) << name;
    for (int k = 1; k <= run_.increments; ++k) EXPECT_DOUBLE_EQ(v[k], get(k)) << name << " " << k;
  }
  // die_load is the one series the synthetic FEM never gives: NaN throughout.
  for (double v : read_all(f.id(), "/metrics/die_load")) EXPECT_TRUE(std::isnan(v));
  // Nor has this run liquid cells: the liquid series are NaN throughout, the frames have none.
  for (const char* name : kLiquidSeries) {
    for (double v : read_all(f.id(), std::string("/metrics/") + name)) {
      EXPECT_TRUE(std::isnan(v)) << name;
    }
  }
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0001/liquid"));
}

TEST_F(ResultsWriterTest, InterfaceHistoryIsExtensibleAndHoldsEveryIncrement) {
  write_run(h5_, run_);
  H5File f(h5_);
  ASSERT_EQ(dims_of(f.id(), "/interface/coords"), (Dims{7, kNodes, 2}));
  ASSERT_EQ(dims_of(f.id(), "/interface/segments"), (Dims{kNodes, 2}));
  const auto coords = read_all(f.id(), "/interface/coords");
  for (int k = 0; k <= run_.increments; ++k) {
    const auto expected = interface(run_, k);
    for (int i = 0; i < 2 * kNodes; ++i) {
      EXPECT_DOUBLE_EQ(coords[k * 2 * kNodes + i], expected.coords(i)) << k << " " << i;
    }
  }
  const auto seg = read_all(f.id(), "/interface/segments");
  for (int i = 0; i < kNodes; ++i) {
    EXPECT_EQ(seg[2 * i], i);
    EXPECT_EQ(seg[2 * i + 1], (i + 1) % kNodes);
  }
  // Extensible along the first axis only, and chunked.
  hid_t ds = H5Dopen2(f.id(), "/interface/coords", H5P_DEFAULT);
  hid_t sp = H5Dget_space(ds);
  hsize_t dims[3], maxdims[3];
  H5Sget_simple_extent_dims(sp, dims, maxdims);
  EXPECT_EQ(maxdims[0], H5S_UNLIMITED);
  EXPECT_EQ(maxdims[1], hsize_t{kNodes});
  hid_t dcpl = H5Dget_create_plist(ds);
  EXPECT_EQ(H5Pget_layout(dcpl), H5D_CHUNKED);
  H5Pclose(dcpl);
  H5Sclose(sp);
  H5Dclose(ds);
}

TEST_F(ResultsWriterTest, DistributionAndCropRectanglePerIncrement) {
  write_run(h5_, run_);
  H5File f(h5_);
  const hsize_t n = run_.increments;
  ASSERT_EQ(dims_of(f.id(), "/distribution/alignment"), (Dims{n, kGrid, kGrid}));
  ASSERT_EQ(dims_of(f.id(), "/distribution/count"), (Dims{n, kGrid, kGrid}));
  ASSERT_EQ(dims_of(f.id(), "/distribution/bounds"), (Dims{n, 4}));
  ASSERT_EQ(dims_of(f.id(), "/crop/rectangle"), (Dims{n, 4}));
  EXPECT_EQ(type_class(f.id(), "/distribution/count"), H5T_INTEGER);
  EXPECT_EQ(number_attr(f.id(), "/distribution", "nx"), kGrid);
  const auto al = read_all(f.id(), "/distribution/alignment");
  const auto cnt = read_all(f.id(), "/distribution/count");
  const auto bounds = read_all(f.id(), "/distribution/bounds");
  const auto crop = read_all(f.id(), "/crop/rectangle");
  for (int k = 1; k <= run_.increments; ++k) {
    const size_t j = k - 1;  // row j holds increment j + 1
    for (int row = 0; row < kGrid; ++row) {
      for (int col = 0; col < kGrid; ++col) {
        const size_t idx = (j * kGrid + row) * kGrid + col;
        EXPECT_DOUBLE_EQ(al[idx], grid_alignment(k, row, col));
        EXPECT_EQ(cnt[idx], grid_count(k, row, col));
      }
    }
    const auto d = report(run_, k).distribution();
    EXPECT_DOUBLE_EQ(bounds[4 * j + 2], d.x1());
    EXPECT_DOUBLE_EQ(bounds[4 * j + 3], d.y1());
    for (int i = 0; i < 4; ++i)
      EXPECT_DOUBLE_EQ(crop[4 * j + i], report(run_, k).crop_rectangle(i));
  }
}

TEST_F(ResultsWriterTest, DistributionMissingAtFirstIncrementIsBackFilledWithNaN) {
  run_.distribution_from_start = false;
  write_run(h5_, run_);
  H5File f(h5_);
  ASSERT_EQ(dims_of(f.id(), "/distribution/alignment")[0], hsize_t(run_.increments));
  const auto al = read_all(f.id(), "/distribution/alignment");
  const auto cnt = read_all(f.id(), "/distribution/count");
  for (int i = 0; i < kGrid * kGrid; ++i) {
    EXPECT_TRUE(std::isnan(al[i]));
    EXPECT_EQ(cnt[i], 0.0);
  }
  EXPECT_DOUBLE_EQ(al[kGrid * kGrid], grid_alignment(2, 0, 0));
}

TEST_F(ResultsWriterTest, FramesHoldTheGrainStateAndTheInterface) {
  write_run(h5_, run_);
  H5File f(h5_);
  // frame_0000 is the packed state from write_setup; then increments 3 and 6.
  const int increments[] = {0, 3, 6};
  for (int i = 0; i < 3; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%04d", i);
    const std::string g = name;
    ASSERT_TRUE(link_exists(f.id(), g)) << g;
    const int k = increments[i];
    EXPECT_EQ(number_attr(f.id(), g, "increment"), k);
    EXPECT_DOUBLE_EQ(number_attr(f.id(), g, "reduction"), reduction(run_, k));
    EXPECT_EQ(dims_of(f.id(), g + "/position"), (Dims{kGrains, 2}));
    EXPECT_EQ(dims_of(f.id(), g + "/angle"), (Dims{kGrains}));
    EXPECT_EQ(dims_of(f.id(), g + "/velocity"), (Dims{kGrains, 2}));
    EXPECT_EQ(dims_of(f.id(), g + "/omega"), (Dims{kGrains}));
    EXPECT_EQ(dims_of(f.id(), g + "/force"), (Dims{kGrains, 2}));
    EXPECT_EQ(dims_of(f.id(), g + "/semi_axes"), (Dims{kGrains, 2}));
    EXPECT_EQ(dims_of(f.id(), g + "/sin_phi"), (Dims{kGrains}));
    EXPECT_EQ(dims_of(f.id(), g + "/major_axis"), (Dims{kGrains, 3}));
    EXPECT_EQ(dims_of(f.id(), g + "/interface"), (Dims{kNodes, 2}));
    const auto expected = frame(run_, k);
    const auto pos = read_all(f.id(), g + "/position");
    const auto angle = read_all(f.id(), g + "/angle");
    const auto vel = read_all(f.id(), g + "/velocity");
    const auto sin_phi = read_all(f.id(), g + "/sin_phi");
    const auto major = read_all(f.id(), g + "/major_axis");
    const auto iface = read_all(f.id(), g + "/interface");
    for (int j = 0; j < kGrains; ++j) {
      EXPECT_DOUBLE_EQ(pos[2 * j + 1], expected.position(2 * j + 1));
      EXPECT_DOUBLE_EQ(angle[j], grain_angle(j, k));
      EXPECT_DOUBLE_EQ(vel[2 * j + 1], expected.velocity(2 * j + 1));
      // φ from the upsetting direction y: |sin φ| = |cos angle| [2.8].
      const double phi = std::atan2(std::cos(angle[j]), std::sin(angle[j]));
      EXPECT_NEAR(sin_phi[j], std::abs(std::sin(phi)), 1e-12);
      EXPECT_NEAR(std::hypot(major[3 * j], major[3 * j + 1]), expected.semi_axes(2 * j), 1e-15);
      EXPECT_NEAR(std::atan2(major[3 * j + 1], major[3 * j]),
                  std::remainder(angle[j], 2 * std::numbers::pi), 1e-12);
      EXPECT_EQ(major[3 * j + 2], 0.0);
    }
    EXPECT_DOUBLE_EQ(iface[4], interface(run_, k).coords(4));
  }
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0003"));
}

TEST_F(ResultsWriterTest, StatusStaysRunningWhenTheWriterIsDestroyedMidRun) {
  write_run(h5_, run_, /*last=*/3, /*complete=*/false);
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/", "status"), "running");
  EXPECT_EQ(dims_of(f.id(), "/metrics/alignment"), Dims{4});
  EXPECT_EQ(dims_of(f.id(), "/interface/coords"), (Dims{4, kNodes, 2}));
  EXPECT_DOUBLE_EQ(read_all(f.id(), "/metrics/alignment")[3], alignment(run_, 3));
}

TEST_F(ResultsWriterTest, FileSurvivesAProcessThatDiesWithoutClosingIt) {
  // The child writes 3 increments and exits without running any destructor: only the flushes
  // after each call stand between it and a corrupt file.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto* w = new ResultsWriter(h5_, run_info());
    w->write_setup(fem_setup(run_), dem_setup(run_));
    for (int k = 1; k <= 3; ++k) w->append_increment(interface(run_, k), report(run_, k), times(k));
    w->write_frame(frame(run_, 3), interface(run_, 3), reduction(run_, 3));
    _exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus));
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/", "status"), "running");
  EXPECT_EQ(number_attr(f.id(), "/", "increments"), 3.0);
  const auto a = read_all(f.id(), "/metrics/alignment");
  ASSERT_EQ(a.size(), 4u);
  EXPECT_DOUBLE_EQ(a[3], alignment(run_, 3));
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0001/position"), (Dims{kGrains, 2}));
}

TEST_F(ResultsWriterTest, UnwindingThroughTheWriterMarksTheRunFailed) {
  try {
    ResultsWriter w(h5_, run_info());
    w.write_setup(fem_setup(run_), dem_setup(run_));
    throw std::runtime_error("DEM service died");
  } catch (const std::runtime_error&) {
  }
  H5File f(h5_);
  EXPECT_TRUE(string_attr(f.id(), "/", "status").starts_with("failed: "));
}

TEST_F(ResultsWriterTest, FailedStatusCarriesTheMessage) {
  {
    ResultsWriter w(h5_, run_info());
    w.set_status("failed: dem_service exited at increment 4");
  }
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/", "status"), "failed: dem_service exited at increment 4");
}

TEST_F(ResultsWriterTest, NoCapsuleMeansNoInterfaceGroup) {
  ResultsWriter w(h5_, run_info());
  w.write_setup(mushy::v1::SetupReply{}, dem_setup(run_));
  mushy::v1::InterfaceState dies;
  dies.set_increment(1);
  dies.set_reduction(0.05);
  dies.set_upper_die(7e-3);
  w.append_increment(dies, report(run_, 1), times(1));
  w.set_status("completed");
  {
    ResultsWriter moved = std::move(w);  // the writer can be handed on
  }
  H5File f(h5_);
  EXPECT_FALSE(link_exists(f.id(), "/interface"));
  EXPECT_EQ(read_all(f.id(), "/metrics/upper_die")[1], 7e-3);
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0000/interface"), (Dims{0, 2}));
}

// ------------------------------------------------------------ the billet (mode "none")

class BilletWriterTest : public ResultsWriterTest {
 protected:
  void SetUp() override {
    ResultsWriterTest::SetUp();
    run_.billet = true;
  }
};

TEST_F(BilletWriterTest, NoInterfaceButTheDiesAreRecordedAtEveryIncrement) {
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_EQ(string_attr(f.id(), "/", "mode"), "none");
  EXPECT_FALSE(link_exists(f.id(), "/interface"));
  const auto upper = read_all(f.id(), "/metrics/upper_die");
  const auto lower = read_all(f.id(), "/metrics/lower_die");
  const auto volume = read_all(f.id(), "/metrics/magnet_volume");
  const auto quality = read_all(f.id(), "/metrics/mesh_quality");
  ASSERT_EQ(upper.size(), size_t(run_.increments + 1));
  // Row 0: the empty FEM setup gives no die positions.
  EXPECT_TRUE(std::isnan(upper[0]));
  EXPECT_TRUE(std::isnan(lower[0]));
  for (int k = 1; k <= run_.increments; ++k) {
    EXPECT_DOUBLE_EQ(upper[k], upper_die(run_, k));
    EXPECT_DOUBLE_EQ(lower[k], lower_die(run_, k));
    // There is no magnet: its volume and mesh quality are missing, not 0.
    EXPECT_TRUE(std::isnan(volume[k])) << k;
    EXPECT_TRUE(std::isnan(quality[k])) << k;
  }
  // No crop rectangle in a billet: NaN rows.
  for (double v : read_all(f.id(), "/crop/rectangle")) EXPECT_TRUE(std::isnan(v));
  // The frames have an empty interface and the die positions as attributes.
  const int increments[] = {0, 3, 6};
  for (int i = 0; i < 3; ++i) {
    const std::string g = "/frames/frame_000" + std::to_string(i);
    EXPECT_EQ(dims_of(f.id(), g + "/interface"), (Dims{0, 2})) << g;
    EXPECT_EQ(dims_of(f.id(), g + "/position"), (Dims{kBilletGrains, 2})) << g;
    const double up = number_attr(f.id(), g, "upper_die");
    const double lo = number_attr(f.id(), g, "lower_die");
    if (increments[i] == 0) {
      EXPECT_TRUE(std::isnan(up) && std::isnan(lo)) << "unknown at setup";
    } else {
      EXPECT_DOUBLE_EQ(up, upper_die(run_, increments[i]));
      EXPECT_DOUBLE_EQ(lo, lower_die(run_, increments[i]));
    }
  }
}

TEST_F(BilletWriterTest, DiePositionsOfAnFemSetupWithoutCoordsAreRowZero) {
  ResultsWriter w(h5_, run_info());
  mushy::v1::SetupReply fem;
  *fem.mutable_interface() = interface(run_, 0);  // die positions, no coords
  w.write_setup(fem, dem_setup(run_));
  w.append_increment(interface(run_, 1), report(run_, 1), times(1));
  w.set_status("completed");
  { ResultsWriter done = std::move(w); }
  H5File f(h5_);
  EXPECT_FALSE(link_exists(f.id(), "/interface"));
  EXPECT_DOUBLE_EQ(read_all(f.id(), "/metrics/upper_die")[0], kBilletMid + kBilletHalf);
  EXPECT_DOUBLE_EQ(read_all(f.id(), "/metrics/lower_die")[0], kBilletMid - kBilletHalf);
  EXPECT_DOUBLE_EQ(number_attr(f.id(), "/frames/frame_0000", "upper_die"),
                   kBilletMid + kBilletHalf);
}

TEST_F(BilletWriterTest, LiquidSeriesFollowTheReportAndAreNaNWhereItHasNone) {
  run_.liquid_from = 3;
  write_run(h5_, run_);
  H5File f(h5_);
  using L = mushy::v1::LiquidReport;
  struct Series {
    const char* unit;
    std::function<double(const L&)> get;
  };
  const std::map<std::string, Series> series = {
      {"liquid_cells", {"1", [](const L& l) { return l.cells(); }}},
      {"liquid_active_cells", {"1", [](const L& l) { return l.active(); }}},
      {"liquid_free_surface_cells", {"1", [](const L& l) { return l.free_surface(); }}},
      {"liquid_volume", {"m^3", [](const L& l) { return l.liquid_volume(); }}},
      {"billet_volume", {"m^3", [](const L& l) { return l.billet_volume(); }}},
      {"liquid_mean_pressure", {"Pa", [](const L& l) { return l.mean_pressure(); }}},
      {"liquid_max_pressure", {"Pa", [](const L& l) { return l.max_pressure(); }}},
      {"liquid_rebuilds", {"1", [](const L& l) { return static_cast<double>(l.rebuilds()); }}},
      {"dem_time_triangulation", {"s", [](const L& l) { return l.triangulation_time(); }}},
      {"dem_time_pressure", {"s", [](const L& l) { return l.pressure_time(); }}},
  };
  ASSERT_EQ(series.size(), std::size(kLiquidSeries));
  for (const auto& [name, s] : series) {
    const std::string path = "/metrics/" + name;
    const auto v = read_all(f.id(), path);
    ASSERT_EQ(v.size(), size_t(run_.increments + 1)) << name;
    EXPECT_EQ(string_attr(f.id(), path, "unit"), s.unit) << name;
    for (int k = 0; k <= run_.increments; ++k) {
      if (k < run_.liquid_from) {
        EXPECT_TRUE(std::isnan(v[k])) << name << " at " << k << ": no LiquidReport";
      } else {
        EXPECT_DOUBLE_EQ(v[k], s.get(report(run_, k).liquid())) << name << " at " << k;
      }
    }
  }
  EXPECT_DOUBLE_EQ(read_all(f.id(), "/metrics/billet_volume")[4], billet_volume(4));
  const auto dem_time = read_all(f.id(), "/metrics/dem_time");
  EXPECT_TRUE(std::isnan(dem_time[0]));
  EXPECT_DOUBLE_EQ(dem_time[5], 0.5);  // DemReport.time = 0.1 k
}

TEST_F(BilletWriterTest, FramesStoreTheLiquidCells) {
  write_run(h5_, run_);
  H5File f(h5_);
  const int increments[] = {0, 3, 6};
  for (int i = 0; i < 3; ++i) {
    const int k = increments[i];
    const std::string g = "/frames/frame_000" + std::to_string(i) + "/liquid";
    SCOPED_TRACE(g);
    ASSERT_TRUE(link_exists(f.id(), g));
    ASSERT_EQ(dims_of(f.id(), g + "/cells"), (Dims{kLiquidCells, 3}));
    ASSERT_EQ(dims_of(f.id(), g + "/pressure"), (Dims{kLiquidCells}));
    ASSERT_EQ(dims_of(f.id(), g + "/solid_fraction"), (Dims{kLiquidCells}));
    ASSERT_EQ(dims_of(f.id(), g + "/status"), (Dims{kLiquidCells}));
    EXPECT_EQ(type_class(f.id(), g + "/cells"), H5T_INTEGER);
    EXPECT_EQ(type_class(f.id(), g + "/status"), H5T_INTEGER);
    EXPECT_EQ(type_class(f.id(), g + "/pressure"), H5T_FLOAT);
    EXPECT_EQ(number_attr(f.id(), g, "count"), kLiquidCells);
    EXPECT_EQ(number_attr(f.id(), g, "active"), 4.0);  // interior + free surface
    const auto cells = read_all(f.id(), g + "/cells");
    const auto p = read_all(f.id(), g + "/pressure");
    const auto sf = read_all(f.id(), g + "/solid_fraction");
    const auto status = read_all(f.id(), g + "/status");
    for (int c = 0; c < kLiquidCells; ++c) {
      for (int v = 0; v < 3; ++v) EXPECT_EQ(cells[3 * c + v], kCellVertices[c][v]);
      EXPECT_DOUBLE_EQ(p[c], cell_pressure(run_, c, k));
      EXPECT_DOUBLE_EQ(sf[c], cell_solid_fraction(c, k));
      EXPECT_EQ(status[c], kCellStatus[c]);
    }
  }
  // Stored in the narrowest type that holds 0..3.
  hid_t ds = H5Dopen2(f.id(), "/frames/frame_0001/liquid/status", H5P_DEFAULT);
  hid_t t = H5Dget_type(ds);
  EXPECT_EQ(H5Tget_size(t), 1u);
  H5Tclose(t);
  H5Dclose(ds);
}

TEST_F(BilletWriterTest, FramesWithoutLiquidCellsHaveNoLiquidGroup) {
  run_.liquid_frames = false;
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_TRUE(link_exists(f.id(), "/frames/frame_0001/position"));
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0001/liquid"));
}

TEST_F(ResultsWriterTest, BadCallsAreRefusedWithAMessage) {
  {
    ResultsWriter w(h5_, run_info());
    expect_error([&] { w.append_increment(interface(run_, 1), report(run_, 1), times(1)); },
                 "before write_setup");
    w.write_setup(fem_setup(run_), dem_setup(run_));
    expect_error([&] { w.write_setup(fem_setup(run_), dem_setup(run_)); }, "twice");
    expect_error([&] { w.append_increment(interface(run_, 1), report(run_, 2), times(1)); },
                 "increment 2");
    w.append_increment(interface(run_, 1), report(run_, 1), times(1));
    expect_error([&] { w.append_increment(interface(run_, 1), report(run_, 1), times(1)); },
                 "must increase");
    auto fewer = interface(run_, 2);
    fewer.mutable_coords()->Truncate(10);
    fewer.clear_segments();
    expect_error([&] { w.append_increment(fewer, report(run_, 2), times(2)); }, "5 nodes");
    auto bad_crop = report(run_, 2);
    bad_crop.add_crop_rectangle(1.0);
    expect_error([&] { w.append_increment(interface(run_, 2), bad_crop, times(2)); },
                 "crop_rectangle");
    auto bigger_grid = report(run_, 2);
    bigger_grid.mutable_distribution()->set_nx(2);
    bigger_grid.mutable_distribution()->set_ny(8);
    expect_error([&] { w.append_increment(interface(run_, 2), bigger_grid, times(2)); },
                 "grid changed");
    expect_error([&] { w.write_frame(frame(run_, 0), interface(run_, 0), 0.0); }, "frame_0000");
    auto short_frame = frame(run_, 1);
    short_frame.mutable_angle()->RemoveLast();
    expect_error([&] { w.write_frame(short_frame, interface(run_, 1), 0.07); }, "Frame.angle");
    expect_error([&] { w.set_status("done"); }, "failed: <message>");
    w.set_status("completed");
  }
  // Nothing refused was written: still one increment and the packed state.
  H5File f(h5_);
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0001"));
  EXPECT_EQ(dims_of(f.id(), "/metrics/increment"), Dims{2});
  EXPECT_EQ(dims_of(f.id(), "/interface/coords")[0], 2u);
}

TEST_F(BilletWriterTest, BadLiquidFieldsAndCoordsAreRefusedWithAMessage) {
  {
    ResultsWriter w(h5_, run_info());
    w.write_setup(fem_setup(run_), dem_setup(run_));
    auto with_coords = interface(run_, 1);
    with_coords.add_coords(0.0);
    with_coords.add_coords(1.0);
    expect_error([&] { w.append_increment(with_coords, report(run_, 1), times(1)); },
                 "had 0 at setup");
    w.append_increment(interface(run_, 1), report(run_, 1), times(1));
    auto bad = [&](auto edit, const std::string& needle) {
      auto fr = frame(run_, 1);
      edit(*fr.mutable_liquid());
      expect_error([&] { w.write_frame(fr, interface(run_, 1), reduction(run_, 1)); }, needle);
    };
    using LF = mushy::v1::LiquidField;
    bad([](LF& l) { l.add_vertices(0); }, "three grain indices");
    bad([](LF& l) { l.set_vertices(2, kBilletGrains); }, "names grain 6");
    bad([](LF& l) { l.mutable_status()->RemoveLast(); }, "LiquidField.status has 4");
    bad([](LF& l) { l.set_status(0, 7); }, "status 7 is not a status");
    bad([](LF& l) { l.add_pressure(1.0); }, "LiquidField.pressure has 6");
    bad([](LF& l) { l.mutable_solid_fraction()->RemoveLast(); }, "LiquidField.solid_fraction");
    // Pressure and solid fraction may be absent: NaN.
    auto bare = frame(run_, 1);
    bare.mutable_liquid()->clear_pressure();
    bare.mutable_liquid()->clear_solid_fraction();
    w.write_frame(bare, interface(run_, 1), reduction(run_, 1));
    w.set_status("completed");
  }
  H5File f(h5_);
  EXPECT_EQ(dims_of(f.id(), "/metrics/increment"), Dims{2});
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0002"));
  for (double v : read_all(f.id(), "/frames/frame_0001/liquid/pressure")) {
    EXPECT_TRUE(std::isnan(v));
  }
}

}  // namespace
}  // namespace mushy::results::testing
