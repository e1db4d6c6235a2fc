// Issue 17, "Resume": runs with liquid cells are checkpointed like the others. A billet run
// killed in the middle (the DEM killed at an increment's DemAdvance) and continued with
// `mushy resume` ends bit for bit where the uninterrupted run does: its grains, its liquid
// cells and their pressures, every metric.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::read_all;
using results::testing::same_values;
using results::testing::string_attr;

// The 2D billet of discs (cases/billet_discs_2d.toml) shortened as in tests/golden, to four
// increments so that the kill lands after two checkpoints; a frame at the end.
const std::string kBillet2D = (kSource / "cases/billet_discs_2d.toml").string() +
                              " --set grains.count=80 --set stroke.final_reduction=4%"
                              " --set stroke.increments=4 --set output.frames_at=[0%,4%]";

// The 3D billet of spheres (cases/billet_spheres_3d.toml), shortened the same way.
const std::string kBillet3D = (kSource / "cases/billet_spheres_3d.toml").string() +
                              " --set grains.count=50 --set stroke.final_reduction=4%"
                              " --set stroke.increments=4 --set output.frames_at=[0%,4%]";

void expect_resumes_bit_identically(const std::string& name, const std::string& model,
                                    const std::vector<std::string>& frame_series) {
  const std::string cmd =
      "run " + (name == "billet_discs_2d" ? kBillet2D : kBillet3D) + " --set liquid.model=" + model;
  const auto whole = scratch(name + "_whole_" + model), broken = scratch(name + "_broken_" + model);
  const Outcome w = run(cmd + " --set run.output_dir=" + whole.string());
  ASSERT_EQ(w.status, 0) << w.output;
  EXPECT_EQ(w.output.find("no checkpoints"), std::string::npos) << w.output;
  const Outcome o =
      run(cmd + " --set run.output_dir=" + broken.string(), "MUSHY_FAULT=dem_advance:3:kill");
  ASSERT_EQ(o.status, 1) << o.output;
  const Outcome r = run("resume " + (broken / name).string() + " --set output.progress=true");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed after increment 2"), std::string::npos) << r.output;
  H5File a((whole / name / "results.h5").string());
  H5File b((broken / name / "results.h5").string());
  EXPECT_EQ(string_attr(b.id(), "/", "status"), "completed");
  std::vector<std::string> series = {"/metrics/alignment",
                                     "/metrics/kinetic_energy",
                                     "/metrics/liquid_volume",
                                     "/metrics/liquid_mean_pressure",
                                     "/metrics/liquid_max_pressure",
                                     "/metrics/liquid_active_cells",
                                     "/metrics/liquid_rebuilds",
                                     "/frames/frame_0001/liquid/cells",
                                     "/frames/frame_0001/liquid/pressure",
                                     "/frames/frame_0001/liquid/solid_fraction"};
  series.insert(series.end(), frame_series.begin(), frame_series.end());
  for (const std::string& s : series)
    EXPECT_TRUE(same_values(read_all(a.id(), s), read_all(b.id(), s))) << s;
}

const std::vector<std::string> kDiscs = {"/frames/frame_0001/position", "/frames/frame_0001/angle"};
const std::vector<std::string> kSpheres = {"/frames/frame_0001/position",
                                           "/frames/frame_0001/omega"};

TEST(BilletResume, KilledBilletOfDiscsWithLiquidCellsResumesToTheUninterruptedResult) {
  expect_resumes_bit_identically("billet_discs_2d", "cells", kDiscs);
}

TEST(BilletResume, KilledBilletOfDiscsWithVolumeConstancyResumesToTheUninterruptedResult) {
  expect_resumes_bit_identically("billet_discs_2d", "cells-volume", kDiscs);
}

TEST(BilletResume, KilledBilletOfSpheresWithLiquidCellsResumesToTheUninterruptedResult) {
  expect_resumes_bit_identically("billet_spheres_3d", "cells", kSpheres);
}

TEST(BilletResume, KilledBilletOfSpheresWithVolumeConstancyResumesToTheUninterruptedResult) {
  expect_resumes_bit_identically("billet_spheres_3d", "cells-volume", kSpheres);
}

}  // namespace
}  // namespace mushy::e2e
