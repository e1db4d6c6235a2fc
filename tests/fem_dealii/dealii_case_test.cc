// The shipped deal.II case runs through the orchestrator and both services, shortened.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/e2e/run_command.h"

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

}  // namespace
}  // namespace mushy::e2e
