// The FEM meshes in the results file (mesh backends): one per increment, across remeshes, and the
// checks on malformed meshes.
#include <gtest/gtest.h>

#include <cmath>

#include "orchestrator/results/results_writer.h"
#include "tests/results/h5_read.h"
#include "tests/results/results_writer_fixture.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

class FemMeshWriterTest : public ResultsWriterTest {
 protected:
  void SetUp() override {
    ResultsWriterTest::SetUp();
    run_.fem_mesh = true;
    run_.mesh_increments = {2, 3, 6};  // 2: no frame there, only append_increment brings it
  }
  // Every stored dataset of /fem/mesh_NNNN against the message it came from.
  void expect_mesh(const H5File& f, int k) {
    const auto m = mesh(run_, k);
    char name[32];
    std::snprintf(name, sizeof name, "/fem/mesh_%04d", k);
    const std::string g = name;
    SCOPED_TRACE(g);
    ASSERT_TRUE(link_exists(f.id(), g));
    const hsize_t nn = m.coords_size() / 2, nc = m.cells_size() / 4;
    EXPECT_EQ(dims_of(f.id(), g + "/coords"), (Dims{nn, 2}));
    EXPECT_EQ(dims_of(f.id(), g + "/cells"), (Dims{nc, 4}));
    EXPECT_EQ(type_class(f.id(), g + "/cells"), H5T_INTEGER);
    hid_t ds = H5Dopen2(f.id(), (g + "/cells").c_str(), H5P_DEFAULT);
    hid_t t = H5Dget_type(ds);
    EXPECT_EQ(H5Tget_size(t), 4u);
    EXPECT_EQ(H5Tget_sign(t), H5T_SGN_NONE);
    H5Tclose(t);
    H5Dclose(ds);
    const auto coords = read_all(f.id(), g + "/coords");
    const auto cells = read_all(f.id(), g + "/cells");
    for (int i = 0; i < m.coords_size(); ++i) EXPECT_DOUBLE_EQ(coords[i], m.coords(i)) << i;
    for (int i = 0; i < m.cells_size(); ++i) EXPECT_EQ(cells[i], m.cells(i)) << i;
    const struct {
      const char* name;
      const char* unit;
      std::function<double(int)> expected;
    } fields[] = {{"effective_strain", "1", [&](int e) { return mesh_strain(run_, k, e); }},
                  {"strain_rate", "1/s", [&](int e) { return mesh_strain_rate(k, e); }},
                  {"flow_stress", "Pa", [&](int e) { return mesh_flow_stress(k, e); }},
                  {"mean_stress", "Pa", [&](int e) { return mesh_mean_stress(k, e); }}};
    for (const auto& field : fields) {
      const std::string path = g + "/" + field.name;
      ASSERT_EQ(dims_of(f.id(), path), Dims{nc}) << field.name;
      EXPECT_EQ(string_attr(f.id(), path, "unit"), field.unit);
      const auto v = read_all(f.id(), path);
      for (hsize_t e = 0; e < nc; ++e) {
        EXPECT_DOUBLE_EQ(v[e], field.expected(static_cast<int>(e))) << field.name << " " << e;
      }
    }
    EXPECT_EQ(string_attr(f.id(), g + "/coords", "unit"), "m");
    EXPECT_EQ(number_attr(f.id(), g, "increment"), k);
    EXPECT_DOUBLE_EQ(number_attr(f.id(), g, "reduction"), reduction(run_, k));
    EXPECT_EQ(number_attr(f.id(), g, "generation"), mesh_generation(run_, k));
    EXPECT_EQ(number_attr(f.id(), g, "axisymmetric"), 0.0);
    EXPECT_DOUBLE_EQ(number_attr(f.id(), g, "upper_die"), interface(run_, k).upper_die());
    EXPECT_DOUBLE_EQ(number_attr(f.id(), g, "lower_die"), interface(run_, k).lower_die());
  }
};

TEST_F(FemMeshWriterTest, AMeshPerIncrementThatBringsOneAcrossARemesh) {
  write_run(h5_, run_);
  H5File f(h5_);
  for (int k : {0, 2, 3, 6}) expect_mesh(f, k);
  for (int k : {1, 4, 5}) {
    EXPECT_FALSE(link_exists(f.id(), "/fem/mesh_000" + std::to_string(k))) << "no mesh sent";
  }
  // The remesh at increment 4 changed both counts; each mesh keeps its own shape.
  EXPECT_NE(dims_of(f.id(), "/fem/mesh_0003/coords")[0],
            dims_of(f.id(), "/fem/mesh_0006/coords")[0]);
  EXPECT_NE(dims_of(f.id(), "/fem/mesh_0003/cells")[0], dims_of(f.id(), "/fem/mesh_0006/cells")[0]);
  // The frames are as without a mesh.
  EXPECT_EQ(dims_of(f.id(), "/frames/frame_0001/position"), (Dims{kGrains, 2}));
}

TEST_F(FemMeshWriterTest, RemeshesDieLoadAndDieAngleAreRecorded) {
  run_.die_angle = 0.05;
  write_run(h5_, run_);
  H5File f(h5_);
  const auto remeshes = read_all(f.id(), "/metrics/remeshes");
  const auto load = read_all(f.id(), "/metrics/die_load");
  const auto quality = read_all(f.id(), "/metrics/mesh_quality");
  ASSERT_EQ(remeshes.size(), size_t(run_.increments + 1));
  EXPECT_EQ(string_attr(f.id(), "/metrics/remeshes", "unit"), "1");
  EXPECT_TRUE(std::isnan(load[0]));
  for (int k = 0; k <= run_.increments; ++k) {
    EXPECT_EQ(remeshes[k], k >= run_.remesh_at ? 1.0 : 0.0) << k;
    if (k > 0) {
      EXPECT_DOUBLE_EQ(load[k], die_load(k)) << k;
    }
    EXPECT_DOUBLE_EQ(quality[k], mesh_quality(run_, k)) << k;
  }
  EXPECT_DOUBLE_EQ(number_attr(f.id(), "/", "die_angle"), 0.05);
}

TEST_F(FemMeshWriterTest, OneMeshPerIncrementTheFirstCallWins) {
  {
    ResultsWriter w(h5_, run_info());
    w.write_setup(fem_setup(run_), dem_setup(run_));
    w.append_increment(interface(run_, 1), report(run_, 1), times(1));
    auto first = interface(run_, 2);
    *first.mutable_mesh() = mesh(run_, 2);
    w.append_increment(first, report(run_, 2), times(2));
    auto other = first;  // a different mesh for the same increment: ignored
    *other.mutable_mesh() = mesh(run_, 5);
    w.write_frame(frame(run_, 2), other, reduction(run_, 2));
    auto late = interface(run_, 3);  // a mesh first seen by write_frame is stored
    late.clear_mesh();
    w.append_increment(late, report(run_, 3), times(3));
    *late.mutable_mesh() = mesh(run_, 3);
    w.write_frame(frame(run_, 3), late, reduction(run_, 3));
    w.set_status("completed");
  }
  H5File f(h5_);
  expect_mesh(f, 2);
  expect_mesh(f, 3);
}

TEST_F(FemMeshWriterTest, ARunWithoutMeshesWritesNoneOfIt) {
  run_.fem_mesh = false;
  write_run(h5_, run_);
  H5File f(h5_);
  EXPECT_FALSE(link_exists(f.id(), "/fem"));
  EXPECT_EQ(number_attr(f.id(), "/", "die_angle"), 0.0);
  // The kinematic backend never remeshes: 0, not missing.
  for (double v : read_all(f.id(), "/metrics/remeshes")) EXPECT_EQ(v, 0.0);
}

TEST_F(FemMeshWriterTest, MalformedMeshesAreRefusedWithAMessageAndNothingWritten) {
  {
    ResultsWriter w(h5_, run_info());
    w.write_setup(fem_setup(run_), dem_setup(run_));
    auto bad = [&](auto edit, const std::string& needle) {
      auto st = interface(run_, 1);
      *st.mutable_mesh() = mesh(run_, 1);
      edit(*st.mutable_mesh());
      expect_error([&] { w.append_increment(st, report(run_, 1), times(1)); }, needle);
      expect_error([&] { w.write_frame(frame(run_, 1), st, reduction(run_, 1)); }, needle);
    };
    using M = mushy::v1::FemMesh;
    bad([](M& m) { m.add_coords(0.0); }, "FemMesh.coords has");
    bad([](M& m) { m.add_cells(0); }, "4 node indices per quadrilateral");
    bad([](M& m) { m.clear_cells(); }, "at least one");
    bad([](M& m) { m.set_cells(5, 1000); }, "names node 1000");
    bad([](M& m) { m.add_strain_rate(1.0); }, "FemMesh.strain_rate has");
    bad([](M& m) { m.mutable_mean_stress()->RemoveLast(); }, "FemMesh.mean_stress has");
    auto bare = interface(run_, 1);  // fields may be absent: NaN
    *bare.mutable_mesh() = mesh(run_, 1);
    bare.mutable_mesh()->clear_flow_stress();
    w.append_increment(bare, report(run_, 1), times(1));
    w.set_status("completed");
  }
  H5File f(h5_);
  EXPECT_EQ(dims_of(f.id(), "/metrics/increment"), Dims{2});
  EXPECT_FALSE(link_exists(f.id(), "/frames/frame_0001"));
  const auto flow = read_all(f.id(), "/fem/mesh_0001/flow_stress");
  ASSERT_EQ(flow.size(), size_t(mesh(run_, 1).cells_size() / 4));
  for (double v : flow) EXPECT_TRUE(std::isnan(v));
}

}  // namespace
}  // namespace mushy::results::testing
