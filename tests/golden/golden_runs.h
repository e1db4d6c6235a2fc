#pragma once
// The runs the golden regression test keeps: every shipped case, shortened as the other
// end-to-end tests shorten them, plus the coupling modes no shipped case uses. Each run's
// /metrics, /frames, /distribution, /interface and /coupling data are stored in
// tests/golden/data/NAME.golden and must come back bit for bit.
#include <string>
#include <vector>

namespace mushy::golden {

struct GoldenRun {
  std::string name;       // the golden file's stem
  std::string case_file;  // relative to the source tree
  std::string overrides;  // --set arguments
};

inline std::vector<GoldenRun> golden_runs() {
  const std::string short2d =
      " --set grains.count=60 --set stroke.final_reduction=4% --set stroke.increments=2"
      " --set output.frames_at=[0%,4%]";
  const std::string small = "cases/tests/small_capsule.toml";
  return {
      {"plane_strain_capsule", "cases/plane_strain_capsule.toml", short2d},
      {"plane_strain_capsule_kinematic", "cases/plane_strain_capsule_kinematic.toml", short2d},
      {"two_way_capsule_dealii", "cases/two_way_capsule_dealii.toml", short2d},
      {"axisymmetric_capsule_fem", "cases/axisymmetric_capsule_fem.toml",
       " --set stroke.final_reduction=10% --set stroke.increments=4"
       " --set output.frames_at=[0%,10%]"},
      {"billet_discs_2d", "cases/billet_discs_2d.toml",
       " --set grains.count=80 --set stroke.final_reduction=2% --set stroke.increments=2"
       " --set output.frames_at=[0%,2%]"},
      {"billet_spheres_3d", "cases/billet_spheres_3d.toml",
       " --set grains.count=50 --set stroke.final_reduction=4% --set stroke.increments=2"
       " --set output.frames_at=[0%,4%]"},
      {"chapter4_ellipses_2d", "cases/chapter4/ellipses_2d.toml",
       " --set stroke.final_reduction=4% --set stroke.increments=2"
       " --set output.frames_at=[0%,4%]"},
      {"chapter4_spheroids_3d", "cases/chapter4/spheroids_3d.toml",
       " --set grains.count=80 --set stroke.final_reduction=4% --set stroke.increments=2"
       " --set output.frames_at=[0%,4%]"},
      {"small_capsule", small, ""},
      {"small_spheroids_3d", "cases/tests/small_spheroids_3d.toml", ""},
      {"small_capsule_one_way_sequential", small, " --set run.pipeline=false"},
      {"small_capsule_two_way_explicit", small,
       " --set run.mode=two-way-explicit --set liquid.cavity_bulk_modulus=2000MPa"},
      {"small_capsule_two_way_iqn_segments", small,
       " --set run.mode=two-way-implicit --set liquid.cavity_bulk_modulus=40000MPa"
       " --set coupling.acceleration=iqn-ils --set coupling.pressure=segments"},
  };
}

}  // namespace mushy::golden
