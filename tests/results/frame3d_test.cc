// Axisymmetric (3D) frames: what the writer stores (every dataset, its shape, sin_phi and the
// orientation derived when one of quaternion / axis is missing), the size checks, the per-cell
// solid fraction of the distribution, the section geometry of the snapshots (spheroid and
// tetrahedron cut by y = 0, each against an independent computation), the 3D snapshot PNG, the
// plots and the summary of a 3D run.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/impl/results_file.h"
#include "orchestrator/results/impl/section.h"
#include "orchestrator/results/impl/snapshot.h"
#include "orchestrator/results/plots.h"
#include "orchestrator/results/results_writer.h"
#include "orchestrator/results/summary.h"
#include "tests/results/h5_read.h"
#include "tests/results/png_read.h"
#include "tests/results/synthetic_run_3d.h"

namespace mushy::results::testing {
namespace {

using internal::Vec3;

// v turned by the unit quaternion q = (w, u): v + 2w (u × v) + 2 u × (u × v).
Vec3 rotate(const std::array<double, 4>& q, const Vec3& v) {
  const Vec3 u{q[1], q[2], q[3]};
  auto cross = [](const Vec3& a, const Vec3& b) {
    return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const Vec3 t = cross(u, v), tt = cross(u, t);
  return {v[0] + 2 * q[0] * t[0] + 2 * tt[0], v[1] + 2 * q[0] * t[1] + 2 * tt[1],
          v[2] + 2 * q[0] * t[2] + 2 * tt[2]};
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

// ------------------------------------------------------------------ the file

class Frame3dFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("frame3d");
    write_run_3d(dir_ / "run.h5");
  }
  std::filesystem::path dir_;
};

TEST_F(Frame3dFileTest, EveryDatasetOfA3dFrameHasItsShapeAndNoAngle) {
  H5File f((dir_ / "run.h5").string());
  const hsize_t n = kGrains3d;
  EXPECT_EQ(number_attr(f.id(), "/setup", "dimension"), 3.0);
  for (const std::string frame :
       {"/frames/frame_0000", "/frames/frame_0001", "/frames/frame_0002"}) {
    SCOPED_TRACE(frame);
    EXPECT_EQ(number_attr(f.id(), frame, "dimension"), 3.0);
    EXPECT_EQ(number_attr(f.id(), frame, "count"), double{n});
    const std::map<std::string, std::vector<hsize_t>> shapes = {{"position", {n, 3}},
                                                                {"quaternion", {n, 4}},
                                                                {"axis", {n, 3}},
                                                                {"velocity", {n, 3}},
                                                                {"omega", {n, 3}},
                                                                {"force", {n, 3}},
                                                                {"semi_axes", {n, 2}},
                                                                {"sin_phi", {n}},
                                                                {"glyph_scale", {n, 3}},
                                                                {"interface", {kNodes, 2}},
                                                                {"interface_xyz", {kNodes, 3}}};
    for (const auto& [name, dims] : shapes) {
      ASSERT_TRUE(link_exists(f.id(), frame + "/" + name)) << name;
      EXPECT_EQ(dims_of(f.id(), frame + "/" + name), dims) << name;
    }
    EXPECT_FALSE(link_exists(f.id(), frame + "/angle"));
    EXPECT_FALSE(link_exists(f.id(), frame + "/major_axis"));
  }
  // frame_0002 is increment 3: its tetrahedra.
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0001/liquid"));
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0002/liquid/cells"), (std::vector<hsize_t>{kTets, 4}));
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0002/liquid/pressure"), (std::vector<hsize_t>{kTets}));
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0002/liquid/status"), (std::vector<hsize_t>{kTets}));
  const auto cells = read_all(f.id(), "/frames/frame_0002/liquid/cells");
  for (int c = 0; c < kTets; ++c) {
    for (int v = 0; v < 4; ++v) EXPECT_EQ(cells[4 * c + v], kTetVertices[c][v]);
    EXPECT_DOUBLE_EQ(read_all(f.id(), "/frames/frame_0002/liquid/pressure")[c], tet_pressure(c, 3));
  }
  EXPECT_EQ(number_attr(f.id(), "/frames/frame_0002/liquid", "active"), 2.0);
}

TEST_F(Frame3dFileTest, ValuesSinPhiGlyphScaleAndTheInterfaceInThePlaneYZero) {
  H5File f((dir_ / "run.h5").string());
  const std::string g = "/frames/frame_0001";  // increment 2
  const auto pos = read_all(f.id(), g + "/position");
  const auto axis = read_all(f.id(), g + "/axis");
  const auto q = read_all(f.id(), g + "/quaternion");
  const auto sin_phi = read_all(f.id(), g + "/sin_phi");
  const auto scale = read_all(f.id(), g + "/glyph_scale");
  const auto omega = read_all(f.id(), g + "/omega");
  for (int i = 0; i < kGrains3d; ++i) {
    const auto& gr = grains_3d()[i];
    for (int c = 0; c < 3; ++c) {
      EXPECT_DOUBLE_EQ(pos[3 * i + c], gr.centre[c]);
      EXPECT_NEAR(axis[3 * i + c], gr.axis[c], 1e-15);
      EXPECT_DOUBLE_EQ(omega[3 * i + c], 0.1 * i - 0.01 * c + 0.05 * 2);
    }
    EXPECT_NEAR(sin_phi[i], sin_phi_3d_of(i), 1e-14);
    // The stored quaternion turns body z onto the stored axis.
    const Vec3 z = rotate({q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]}, {0, 0, 1});
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(z[c], axis[3 * i + c], 1e-14);
    EXPECT_DOUBLE_EQ(scale[3 * i], 2 * gr.a);
    EXPECT_DOUBLE_EQ(scale[3 * i + 1], 2 * gr.b);
    EXPECT_DOUBLE_EQ(scale[3 * i + 2], 2 * gr.b);
  }
  const auto iface = read_all(f.id(), g + "/interface");
  const auto xyz = read_all(f.id(), g + "/interface_xyz");
  for (int i = 0; i < kNodes; ++i) {
    EXPECT_EQ(xyz[3 * i], iface[2 * i]);
    EXPECT_EQ(xyz[3 * i + 1], 0.0);
    EXPECT_EQ(xyz[3 * i + 2], iface[2 * i + 1]);
  }
}

TEST_F(Frame3dFileTest, TheReaderGivesThe3dFrame) {
  const internal::ResultsFile rf(dir_ / "run.h5");
  EXPECT_EQ(rf.dimension(), 3u);
  const auto names = rf.frame_names();
  ASSERT_EQ(names.size(), 3u);
  const auto fr = rf.frame(names[2]);
  EXPECT_TRUE(fr.three_d());
  EXPECT_EQ(fr.count, size_t{kGrains3d});
  EXPECT_TRUE(fr.angle.empty());
  ASSERT_EQ(fr.axis.size(), 3u * kGrains3d);
  ASSERT_EQ(fr.quaternion.size(), 4u * kGrains3d);
  EXPECT_EQ(fr.vertices_per_cell, 4u);
  EXPECT_EQ(fr.liquid_count(), size_t{kTets});
  EXPECT_DOUBLE_EQ(fr.coord(3, 2), grains_3d()[3].centre[2]);
  EXPECT_DOUBLE_EQ(fr.coord(3, 1), grains_3d()[3].centre[1]);
  EXPECT_FALSE(fr.all_discs());
  // A 2D file reads as dimension 2.
  const auto dir2 = scratch_dir("frame3d_2d");
  write_run(dir2 / "run.h5", SyntheticRun{});
  const internal::ResultsFile rf2(dir2 / "run.h5");
  EXPECT_EQ(rf2.dimension(), 2u);
  EXPECT_EQ(rf2.frame(rf2.frame_names()[0]).dimension, 2u);
}

TEST(Frame3dOrientationTest, AMissingQuaternionOrAxisIsDerivedFromTheOther) {
  const auto dir = scratch_dir("frame3d_orientation");
  const SyntheticRun s = run_3d();
  {
    ResultsWriter w(dir / "run.h5", run_info());
    auto dem = dem_setup(s);
    *dem.mutable_frame() = frame_3d(0, false, /*with_quaternion=*/false, /*with_axis=*/true);
    w.write_setup(fem_setup(s), dem);
    w.append_increment(interface(s, 1), report_3d(1), times(1));
    w.write_frame(frame_3d(1, false, /*with_quaternion=*/true, /*with_axis=*/false),
                  interface(s, 1), reduction(s, 1));
  }
  H5File f((dir / "run.h5").string());
  for (const std::string g : {"/frames/frame_0000", "/frames/frame_0001"}) {
    const auto axis = read_all(f.id(), g + "/axis");
    const auto q = read_all(f.id(), g + "/quaternion");
    const auto sin_phi = read_all(f.id(), g + "/sin_phi");
    for (int i = 0; i < kGrains3d; ++i) {
      const std::array<double, 4> qi{q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]};
      EXPECT_NEAR(std::hypot(std::hypot(qi[0], qi[1]), std::hypot(qi[2], qi[3])), 1.0, 1e-14);
      const Vec3 z = rotate(qi, {0, 0, 1});
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(axis[3 * i + c], grains_3d()[i].axis[c], 1e-14) << g << " grain " << i;
        EXPECT_NEAR(z[c], grains_3d()[i].axis[c], 1e-14) << g << " grain " << i;
      }
      EXPECT_NEAR(sin_phi[i], sin_phi_3d_of(i), 1e-14);
    }
  }
}

// ------------------------------------------------------------------ the size checks

class Frame3dChecksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("frame3d_checks");
    w_.emplace(dir_ / "run.h5", run_info());
    auto dem = dem_setup(s_);
    *dem.mutable_frame() = frame_3d(0, false);
    w_->write_setup(fem_setup(s_), dem);
  }
  std::string write(const mushy::v1::Frame& f) {
    return message_of([&] { w_->write_frame(f, interface(s_, 1), reduction(s_, 1)); });
  }
  std::filesystem::path dir_;
  SyntheticRun s_ = run_3d();
  std::optional<ResultsWriter> w_;
};

TEST_F(Frame3dChecksTest, AFieldOfTheWrongSizeIsRejectedByNameWithTheCounts) {
  auto f = frame_3d(1, false);
  f.mutable_position()->Truncate(2 * kGrains3d);  // x, y only
  EXPECT_EQ(write(f),
            "Frame.position has 18 values; expected 27 (3 per grain, count 9, "
            "dimension 3) or none");
  f = frame_3d(1, false);
  f.mutable_quaternion()->Truncate(3 * kGrains3d);
  EXPECT_EQ(write(f),
            "Frame.quaternion has 27 values; expected 36 (4 per grain, count 9, "
            "dimension 3) or none");
  f = frame_3d(1, false);
  f.mutable_axis()->RemoveLast();
  EXPECT_NE(write(f).find("Frame.axis has 26 values; expected 27"), std::string::npos);
  f = frame_3d(1, false);
  f.mutable_omega()->Truncate(kGrains3d);  // a 2D omega
  EXPECT_NE(write(f).find("Frame.omega has 9 values; expected 27"), std::string::npos);
  f = frame_3d(1, false);
  f.add_angle(0.1);
  EXPECT_NE(write(f).find("Frame.angle has 1 values"), std::string::npos);
  f = frame_3d(1, false);
  f.clear_axis();
  f.clear_quaternion();
  EXPECT_NE(write(f).find("needs position, semi_axes and quaternion or axis"), std::string::npos);
  f = frame_3d(1, false);
  f.set_axis(3, 0);
  f.set_axis(4, 0);
  f.set_axis(5, 0);
  EXPECT_NE(write(f).find("Frame.axis of grain 1 has length 0"), std::string::npos);
  f = frame_3d(1, false);
  f.set_dimension(4);
  EXPECT_NE(write(f).find("Frame.dimension is 4; allowed: 2 (or 0)"), std::string::npos);
  // A 2D frame with 3D orientation fields forgot its dimension.
  f = frame_3d(1, false);
  f.set_dimension(0);
  f.mutable_position()->Truncate(2 * kGrains3d);
  f.mutable_velocity()->Clear();
  f.mutable_omega()->Clear();
  f.mutable_force()->Clear();
  for (int i = 0; i < kGrains3d; ++i) f.add_angle(0.0);
  EXPECT_NE(write(f).find("Frame.quaternion has 36 values but Frame.dimension is 0"),
            std::string::npos);
  // Nothing of the rejected frames was stored.
  w_.reset();
  H5File h((dir_ / "run.h5").string());
  EXPECT_FALSE(link_exists(h.id(), "/frames/frame_0001"));
}

TEST_F(Frame3dChecksTest, TetrahedraMustHaveFourGrainsEachAndBelongTo3dFrames) {
  auto f = frame_3d(1, true);
  f.mutable_liquid()->mutable_vertices()->RemoveLast();
  EXPECT_EQ(
      write(f),
      "write_frame: LiquidField.vertices has 11 values; expected four grain indices per cell");
  f = frame_3d(1, true);
  f.mutable_liquid()->set_vertices_per_cell(3);
  EXPECT_NE(write(f).find("its cells must be tetrahedra: vertices_per_cell = 4"),
            std::string::npos);
  f = frame_3d(1, true);
  f.mutable_liquid()->set_vertices_per_cell(5);
  EXPECT_NE(write(f).find("vertices_per_cell is 5; allowed: 3"), std::string::npos);
  f = frame_3d(1, true);
  f.mutable_liquid()->set_vertices(0, kGrains3d);
  EXPECT_NE(write(f).find("names grain 9; the frame has 9 grains"), std::string::npos);
  f = frame_3d(1, true);
  f.mutable_liquid()->mutable_pressure()->RemoveLast();
  EXPECT_NE(write(f).find("LiquidField.pressure has 2 values; expected one per cell (3)"),
            std::string::npos);
  EXPECT_EQ(write(frame_3d(1, true)), "(no std::invalid_argument)");
}

TEST(Frame3dSetupTest, ABadPackedFrameIsRejectedBeforeTheSetupIsWritten) {
  const auto dir = scratch_dir("frame3d_setup");
  const SyntheticRun s = run_3d();
  {
    ResultsWriter w(dir / "run.h5", run_info());
    auto dem = dem_setup(s);
    *dem.mutable_frame() = frame_3d(0, false);
    dem.mutable_frame()->mutable_semi_axes()->RemoveLast();
    EXPECT_EQ(message_of([&] { w.write_setup(fem_setup(s), dem); }),
              "Frame.semi_axes has 17 values; expected 18 (2 per grain, count 9, dimension 3) or "
              "none");
  }
  H5File f((dir / "run.h5").string());
  EXPECT_FALSE(link_exists(f.id(), "/metrics"));
  EXPECT_FALSE(link_exists(f.id(), "/setup"));
}

TEST(Frame2dTetrahedraTest, APlaneStrainFrameCannotHaveTetrahedra) {
  const auto dir = scratch_dir("frame2d_tets");
  SyntheticRun s;
  ResultsWriter w(dir / "run.h5", run_info());
  w.write_setup(fem_setup(s), dem_setup(s));
  auto f = frame(s, 1);
  auto* l = f.mutable_liquid();
  l->set_vertices_per_cell(4);
  for (uint32_t v : {0u, 1u, 2u, 3u}) l->add_vertices(v);
  l->add_status(0);
  EXPECT_NE(message_of([&] {
              w.write_frame(f, interface(s, 1), reduction(s, 1));
            }).find("tetrahedra need Frame.dimension = 3"),
            std::string::npos);
}

// ------------------------------------------------------------------ the distribution

TEST_F(Frame3dFileTest, TheDistributionKeepsItsSolidFractionNextToTheAlignment) {
  H5File f((dir_ / "run.h5").string());
  const std::vector<hsize_t> dims{kIncrements3d, kGrid, kGrid};
  ASSERT_EQ(dims_of(f.id(), "/distribution/solid_fraction"), dims);
  EXPECT_EQ(dims_of(f.id(), "/distribution/alignment"), dims);
  const auto sf = read_all(f.id(), "/distribution/solid_fraction");
  for (int j = 0; j < kIncrements3d; ++j) {
    const int k = j + 1;
    for (int c = 0; c < kGrid * kGrid; ++c) {
      const double v = sf[j * kGrid * kGrid + c];
      if (k < 2) {
        EXPECT_TRUE(std::isnan(v)) << "increment 1 had none";
      } else {
        EXPECT_DOUBLE_EQ(v, grid_solid_fraction(k, c / kGrid, c % kGrid));
      }
    }
  }
  const internal::ResultsFile rf(dir_ / "run.h5");
  const auto d = rf.final_distribution();
  ASSERT_TRUE(d);
  ASSERT_EQ(d->solid_fraction.size(), size_t{kGrid * kGrid});
  EXPECT_DOUBLE_EQ(d->solid_fraction[5], grid_solid_fraction(3, 1, 1));
}

TEST(DistributionSolidFractionTest, AbsentInA2dRunAndAWrongSizeIsRejected) {
  const auto dir = scratch_dir("dist_sf");
  SyntheticRun s;
  write_run(dir / "run.h5", s, 2);
  {
    H5File f((dir / "run.h5").string());
    EXPECT_TRUE(link_exists(f.id(), "/distribution/alignment"));
    EXPECT_FALSE(link_exists(f.id(), "/distribution/solid_fraction"));
  }
  ResultsWriter w(dir / "run2.h5", run_info());
  w.write_setup(fem_setup(s), dem_setup(s));
  auto rep = report(s, 1);
  rep.mutable_distribution()->add_solid_fraction(0.5);
  EXPECT_EQ(message_of([&] { w.append_increment(interface(s, 1), rep, times(1)); }),
            "append_increment: Distribution is 4 x 4 but has 1 solid_fraction values; expected "
            "one per cell (16) or none");
}

TEST(DistributionSolidFractionTest, AResumedRunEndsWithTheSameSolidFraction) {
  const auto dir = scratch_dir("dist_sf_resume");
  write_run_3d(dir / "whole.h5");
  // The same run interrupted after increment 2 (its solid fraction started at 2), cut back to
  // increment 1 and continued.
  const SyntheticRun s = run_3d();
  {
    ResultsWriter w(dir / "resumed.h5", run_info());
    auto dem = dem_setup(s);
    *dem.mutable_frame() = frame_3d(0, false);
    w.write_setup(fem_setup(s), dem);
    for (int k = 1; k <= 2; ++k) w.append_increment(interface(s, k), report_3d(k), times(k));
  }
  {
    auto w = ResultsWriter::reopen(dir / "resumed.h5", 1);
    for (int k = 2; k <= kIncrements3d; ++k)
      w.append_increment(interface(s, k), report_3d(k), times(k));
  }
  H5File a((dir / "whole.h5").string()), b((dir / "resumed.h5").string());
  EXPECT_TRUE(same_values(read_all(a.id(), "/distribution/solid_fraction"),
                          read_all(b.id(), "/distribution/solid_fraction")));
  EXPECT_EQ(dims_of(b.id(), "/distribution/solid_fraction"),
            dims_of(a.id(), "/distribution/solid_fraction"));
}

// ------------------------------------------------------------------ section geometry

// Points of the spheroid's surface on y = 0, found by bisection along its meridians (body
// frame, turned by the quaternion): an independent route to the section.
std::vector<Vec3> surface_points_on_plane(const Vec3& c, const std::array<double, 4>& q, double a,
                                          double b) {
  std::vector<Vec3> out;
  auto point = [&](double theta, double phi) {
    const Vec3 body{b * std::sin(theta) * std::cos(phi), b * std::sin(theta) * std::sin(phi),
                    a * std::cos(theta)};
    const Vec3 r = rotate(q, body);
    return Vec3{c[0] + r[0], c[1] + r[1], c[2] + r[2]};
  };
  for (int j = 0; j < 72; ++j) {
    const double phi = 2 * std::numbers::pi * j / 72;
    constexpr int kSteps = 400;
    for (int i = 0; i < kSteps; ++i) {
      double t0 = std::numbers::pi * i / kSteps, t1 = std::numbers::pi * (i + 1) / kSteps;
      double y0 = point(t0, phi)[1], y1 = point(t1, phi)[1];
      if (!(y0 * y1 < 0)) continue;
      for (int it = 0; it < 100; ++it) {
        const double tm = 0.5 * (t0 + t1), ym = point(tm, phi)[1];
        if (y0 * ym <= 0) {
          t1 = tm;
        } else {
          t0 = tm;
          y0 = ym;
        }
      }
      out.push_back(point(0.5 * (t0 + t1), phi));
    }
  }
  return out;
}

double ellipse_level(const internal::Ellipse& e, double u, double v) {
  const double du = u - e.cu, dv = v - e.cv;
  const double ca = std::cos(e.angle), sa = std::sin(e.angle);
  const double p = du * ca + dv * sa, r = -du * sa + dv * ca;
  return p * p / (e.a * e.a) + r * r / (e.b * e.b);
}

TEST(SpheroidSectionTest, SurfacePointsOnThePlaneLieOnTheSectionEllipse) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const double b = 0.5e-3 * (1 + 0.5 * (u(rng) + 1)), a = b * (1.2 + (u(rng) + 1));
    std::array<double, 4> q{u(rng), u(rng), u(rng), u(rng)};
    const double ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& x : q) x /= ql;
    const Vec3 axis = rotate(q, {0, 0, 1});
    const Vec3 c{1e-3 * u(rng), 0.6 * b * u(rng), 2e-3 + 1e-3 * u(rng)};
    const auto e = internal::spheroid_section_y0(c, axis, a, b);
    ASSERT_TRUE(e) << "trial " << trial << ": |c_y| < b, the plane cuts it";
    EXPECT_GE(e->a, e->b);
    const auto pts = surface_points_on_plane(c, q, a, b);
    ASSERT_GT(pts.size(), 50u);
    for (const auto& p : pts) {
      ASSERT_NEAR(p[1], 0.0, 1e-15);
      EXPECT_NEAR(ellipse_level(*e, p[0], p[2]), 1.0, 1e-9) << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SpheroidSectionTest, ASphereGivesACircleOfRadiusSqrtRSquaredMinusDSquared) {
  const double r = 2e-3;
  for (double d : {0.0, 0.5e-3, -1.2e-3, 1.9e-3}) {
    const auto e = internal::spheroid_section_y0({1e-3, d, -3e-3}, {0.3, -0.2, 0.9}, r, r);
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->a, std::sqrt(r * r - d * d), 1e-15);
    EXPECT_NEAR(e->b, std::sqrt(r * r - d * d), 1e-15);
    EXPECT_NEAR(e->cu, 1e-3, 1e-15);
    EXPECT_NEAR(e->cv, -3e-3, 1e-15);
  }
  EXPECT_FALSE(internal::spheroid_section_y0({0, 2.01e-3, 0}, {0, 0, 1}, r, r));
}

TEST(SpheroidSectionTest, AnAxisInThePlaneGivesSemiAxesAB) {
  const double a = 3e-3, b = 1e-3;
  auto e = internal::spheroid_section_y0({0.5e-3, 0, 2e-3}, {1, 0, 0}, a, b);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->a, a, 1e-15);
  EXPECT_NEAR(e->b, b, 1e-15);
  EXPECT_NEAR(std::sin(e->angle), 0.0, 1e-12);                     // along x
  e = internal::spheroid_section_y0({0, 0, 0}, {0, 0, -2}, a, b);  // along z, any length
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->a, a, 1e-15);
  EXPECT_NEAR(e->b, b, 1e-15);
  EXPECT_NEAR(std::abs(std::sin(e->angle)), 1.0, 1e-12);
  // Along y, the plane cuts across the symmetry axis: a circle of radius b.
  e = internal::spheroid_section_y0({0, 0, 0}, {0, 1, 0}, a, b);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->a, b, 1e-15);
  EXPECT_NEAR(e->b, b, 1e-15);
}

TEST(SpheroidSectionTest, CutExactlyWhileThePlaneIsWithinTheSpheroidsHalfExtentInY) {
  // The half extent along y of a spheroid with unit axis n: sqrt(a² n_y² + b² (1 − n_y²)).
  const double a = 2e-3, b = 0.7e-3;
  const Vec3 n{0.48, 0.6, 0.64};
  const double extent = std::sqrt(a * a * n[1] * n[1] + b * b * (1 - n[1] * n[1]));
  EXPECT_TRUE(internal::spheroid_section_y0({0, 0.999 * extent, 0}, n, a, b));
  EXPECT_TRUE(internal::spheroid_section_y0({0, -0.999 * extent, 0}, n, a, b));
  EXPECT_FALSE(internal::spheroid_section_y0({0, 1.001 * extent, 0}, n, a, b));
  EXPECT_THROW(internal::spheroid_section_y0({0, 0, 0}, {0, 0, 0}, a, b), std::invalid_argument);
  EXPECT_THROW(internal::spheroid_section_y0({0, 0, 0}, n, 0, b), std::invalid_argument);
}

double shoelace(const std::vector<std::array<double, 2>>& p) {
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const auto& q = p[i];
    const auto& r = p[(i + 1) % p.size()];
    s += q[0] * r[1] - r[0] * q[1];
  }
  return 0.5 * s;  // positive: counter-clockwise
}

TEST(TetrahedronSectionTest, ATriangleCutHasTheAreaOfTheScaledFace) {
  // The corner tetrahedron x, y, z >= 0, x + y + z <= 1, lowered by t: cut at y = t of the
  // original, {x, z >= 0, x + z <= 1 − t}, area (1 − t)² / 2.
  for (double t : {0.1, 0.35, 0.8}) {
    const std::array<Vec3, 4> p{{{0, -t, 0}, {1, -t, 0}, {0, 1 - t, 0}, {0, -t, 1}}};
    const auto poly = internal::tetrahedron_section_y0(p);
    ASSERT_EQ(poly.size(), 3u);
    EXPECT_NEAR(shoelace(poly), (1 - t) * (1 - t) / 2, 1e-14) << t;
  }
}

TEST(TetrahedronSectionTest, AQuadrilateralCutHasTheRectanglesArea) {
  // Edges (−1, −1, 0)–(1, −1, 0) and (0, 1, −1)–(0, 1, 1): at height y = h the section is a
  // rectangle 2(1 − s) by 2s, s = (h + 1) / 2.
  for (double h : {-0.5, 0.0, 0.3}) {
    const std::array<Vec3, 4> p{{{-1, -1 - h, 0}, {1, -1 - h, 0}, {0, 1 - h, -1}, {0, 1 - h, 1}}};
    const auto poly = internal::tetrahedron_section_y0(p);
    ASSERT_EQ(poly.size(), 4u);
    const double s = (h + 1) / 2;
    EXPECT_NEAR(shoelace(poly), 4 * s * (1 - s), 1e-14) << h;
  }
}

TEST(TetrahedronSectionTest, TheSectionAreasIntegrateToTheVolume) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 5; ++trial) {
    std::array<Vec3, 4> p;
    for (auto& v : p) v = {u(rng), u(rng), u(rng)};
    const Vec3 e1{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const Vec3 e2{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const Vec3 e3{p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]};
    const double volume =
        std::abs(e1[0] * (e2[1] * e3[2] - e2[2] * e3[1]) - e1[1] * (e2[0] * e3[2] - e2[2] * e3[0]) +
                 e1[2] * (e2[0] * e3[1] - e2[1] * e3[0])) /
        6;
    // Midpoint rule over the plane's height: shift the tetrahedron instead of the plane.
    constexpr int kSlices = 4000;
    const double lo = -1, hi = 1, dy = (hi - lo) / kSlices;
    double integral = 0;
    for (int i = 0; i < kSlices; ++i) {
      const double y = lo + (i + 0.5) * dy;
      std::array<Vec3, 4> shifted = p;
      for (auto& v : shifted) v[1] -= y;
      const auto poly = internal::tetrahedron_section_y0(shifted);
      if (!poly.empty()) {
        EXPECT_GT(shoelace(poly), 0) << "counter-clockwise";
        integral += shoelace(poly) * dy;
      }
    }
    EXPECT_NEAR(integral, volume, 2e-6 * std::max(volume, 1e-3)) << trial;
  }
}

TEST(TetrahedronSectionTest, NoSectionWhenThePlaneMissesOrOnlyTouches) {
  EXPECT_TRUE(
      internal::tetrahedron_section_y0({{{0, 1, 0}, {1, 1, 0}, {0, 2, 0}, {0, 1, 1}}}).empty());
  // An edge on the plane, the rest above.
  EXPECT_TRUE(
      internal::tetrahedron_section_y0({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 1}}}).empty());
  // A face on the plane: that face.
  const auto face =
      internal::tetrahedron_section_y0({{{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}}});
  ASSERT_EQ(face.size(), 3u);
  EXPECT_NEAR(std::abs(shoelace(face)), 0.5, 1e-15);
}

TEST(OrientationTest, QuaternionAndAxisAgreeAndSinPhiIsSqrtOneMinusNzSquared) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 n0{u(rng), u(rng), u(rng)};
    const double l = std::sqrt(n0[0] * n0[0] + n0[1] * n0[1] + n0[2] * n0[2]);
    const Vec3 n{n0[0] / l, n0[1] / l, n0[2] / l};
    const auto q = internal::quaternion_from_axis(n0);
    const Vec3 z = rotate(q, {0, 0, 1});
    const Vec3 back = internal::axis_from_quaternion(q);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(z[c], n[c], 1e-14);
      EXPECT_NEAR(back[c], n[c], 1e-14);
    }
    // |sin φ| from the angle between the axis and z.
    EXPECT_NEAR(internal::sin_phi_3d(n0), std::sin(std::acos(n[2])), 1e-12);
  }
  const auto down = internal::quaternion_from_axis({0, 0, -1});
  EXPECT_NEAR(rotate(down, {0, 0, 1})[2], -1.0, 1e-15);
  EXPECT_TRUE(std::isnan(internal::sin_phi_3d({0, 0, 0})));
}

// ------------------------------------------------------------------ plots and summary

void expect_colour(Pixel p, Rgb c) {
  EXPECT_NEAR(p.r, 255.0 * c.r, 1.5);
  EXPECT_NEAR(p.g, 255.0 * c.g, 1.5);
  EXPECT_NEAR(p.b, 255.0 * c.b, 1.5);
}

class Plots3dTest : public ::testing::Test {
 protected:
  // ctest runs each test in its own process, in parallel: one folder per process.
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(scratch_dir("plots3d_" + std::to_string(::getpid())));
    write_run_3d(*dir_ / "run.h5");
    written_ =
        new std::vector<std::filesystem::path>(write_plots(*dir_ / "run.h5", *dir_ / "plots"));
    write_summary(*dir_ / "run.h5", *dir_ / "summary.txt");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete written_;
  }
  static internal::FrameData frame(size_t i) {
    const internal::ResultsFile f(*dir_ / "run.h5");
    return f.frame(f.frame_names().at(i));
  }
  static std::filesystem::path* dir_;
  static std::vector<std::filesystem::path>* written_;
};
std::filesystem::path* Plots3dTest::dir_ = nullptr;
std::vector<std::filesystem::path>* Plots3dTest::written_ = nullptr;

TEST_F(Plots3dTest, WritesTheSnapshotsAndMeshFiguresOfA3dRun) {
  for (const char* name : {"alignment.png", "snapshot_000.png", "snapshot_014.png",
                           "snapshot_021.png", "fem_mesh_000.png", "fem_mesh_021.png"}) {
    const auto p = *dir_ / "plots" / name;
    EXPECT_TRUE(std::find(written_->begin(), written_->end(), p) != written_->end()) << name;
    ASSERT_TRUE(std::filesystem::exists(p)) << name;
    EXPECT_GT(std::filesystem::file_size(p), 1000u) << name;
  }
}

TEST_F(Plots3dTest, GrainsOnThePlaneCarryTheirSinPhiColourAndTheOffPlaneOneIsAbsent) {
  const auto fr = frame(1);  // increment 2, no liquid
  const auto canvas = internal::snapshot_canvas(fr);
  const Png png(*dir_ / "plots" / "snapshot_014.png");
  ASSERT_EQ(png.width(), internal::kPlotWidth);
  const int x0 = static_cast<int>(canvas.left()) + 2, x1 = static_cast<int>(canvas.right()) - 2;
  const int y0 = static_cast<int>(canvas.top()) + 2, y1 = static_cast<int>(canvas.bottom()) - 2;
  for (int i : {0, 1, 2, 3}) {
    SCOPED_TRACE("grain " + std::to_string(i));
    const auto e = internal::grain_section(fr, static_cast<size_t>(i));
    ASSERT_TRUE(e);
    // Its section's centre carries its colour; and many pixels of the plot do.
    expect_colour(png.at(canvas.px(1e3 * e->cu), canvas.py(1e3 * e->cv)),
                  viridis(sin_phi_3d_of(i)));
    EXPECT_GT(png.count(viridis(sin_phi_3d_of(i)), 2, x0, y0, x1, y1), 100);
  }
  // The grain 3 mm off the plane (1 mm semi-axis): not one pixel of its colour in the axes box
  // (the colour bar, right of it, has every colour of the map).
  EXPECT_FALSE(internal::grain_section(fr, kOffPlaneGrain));
  EXPECT_EQ(png.count(viridis(sin_phi_3d_of(kOffPlaneGrain)), 2, x0, y0, x1, y1), 0);
  // The centre of grain 0's section is where its centre is (it lies on the plane).
  const auto e0 = internal::grain_section(fr, 0);
  EXPECT_NEAR(e0->cu, grains_3d()[0].centre[0], 1e-15);
  EXPECT_NEAR(e0->cv, grains_3d()[0].centre[2], 1e-15);
}

TEST_F(Plots3dTest, TheCutTetrahedronIsFilledByItsPressureUnderNeutralGrains) {
  const auto fr = frame(2);  // increment 3, tetrahedra
  const auto canvas = internal::snapshot_canvas(fr);
  const auto scale = internal::pressure_scale(fr);
  ASSERT_TRUE(scale);
  const Png png(*dir_ / "plots" / "snapshot_021.png");
  // Cell 0's section: the square x in [-0.5, 0.5] mm, z in [2, 3] mm.
  const auto poly = internal::cell_section(fr, 0);
  ASSERT_EQ(poly.size(), 4u);
  EXPECT_NEAR(shoelace(poly), 1e-6, 1e-15);
  for (double dx : {-0.3, 0.0, 0.3}) {
    expect_colour(png.at(canvas.px(dx), canvas.py(2.5 + 0.3 * dx)),
                  scale->colour(tet_pressure(0, 3)));
  }
  // Outside the square (and off every grain) the background stays white, also inside the
  // section of the exterior cell 2 (x in [0.09, 0.88] mm at z = 3.3 mm): not drawn.
  expect_colour(png.at(canvas.px(0.0), canvas.py(3.3)), {1, 1, 1});
  ASSERT_FALSE(internal::cell_section(fr, 2).empty());
  expect_colour(png.at(canvas.px(0.48), canvas.py(3.3)), {1, 1, 1});
  // Over the liquid the grains are neutral.
  const auto e = internal::grain_section(fr, 0);
  expect_colour(png.at(canvas.px(1e3 * e->cu), canvas.py(1e3 * e->cv)), internal::kGrainNeutral);
}

TEST_F(Plots3dTest, TheSummaryDescribesTheAxisymmetricRunWithoutCropLoss) {
  std::ifstream in(*dir_ / "summary.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  EXPECT_NE(s.find("(axisymmetric, 9 spheroids)"), std::string::npos) << s;
  EXPECT_EQ(s.find("C [3.1]   p interface"), std::string::npos) << "no crop-loss column in 3D";
  EXPECT_NE(s.find("the crop loss C [3.1] is not defined in 3D"), std::string::npos);
  EXPECT_NE(s.find("pi/4 = 0.7854"), std::string::npos);
  EXPECT_EQ(s.find("2/pi"), std::string::npos);
  EXPECT_NE(s.find("rings of the meridian half-plane, top row first; r "), std::string::npos);
  EXPECT_NE(s.find("solid fraction per cell:"), std::string::npos);
  char last_row[64];
  std::snprintf(last_row, sizeof last_row, "%7.3f", grid_solid_fraction(3, kGrid - 1, 0));
  EXPECT_NE(s.find(last_row), std::string::npos);
}

TEST(Summary2dTest, APlaneStrainSummaryKeepsTheCropLossAndTwoOverPi) {
  const auto dir = scratch_dir("summary2d_unchanged");
  write_run(dir / "run.h5", SyntheticRun{});
  write_summary(dir / "run.h5", dir / "summary.txt");
  std::ifstream in(dir / "summary.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  EXPECT_NE(s.find("C [3.1]   p interface"), std::string::npos);
  EXPECT_NE(s.find("2/pi = 0.6366"), std::string::npos);
  EXPECT_EQ(s.find("axisymmetric"), std::string::npos);
  EXPECT_EQ(s.find("solid fraction per cell"), std::string::npos);
}

}  // namespace
}  // namespace mushy::results::testing
