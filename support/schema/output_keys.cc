// The keys of what a run measures and writes: [metrics], [output].
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [metrics]: the alignment grid and the crop loss [3.1].
void declare_metrics_keys(std::vector<KeySpec>& k) {
  k.push_back(integer_list("metrics", "grid", "[4, 4]", 2, "[1, 1000]",
                           "Cells [nx, ny] of the alignment distribution over the magnet.")
                  .to_dem("metrics.grid_nx", 0)
                  .to_dem("metrics.grid_ny", 1));
  k.push_back(
      integer("metrics", "crop_samples", "400", "[16, 100000]",
              "Horizontal lines sampled by the largest-rectangle search of the crop loss C [3.1].")
          .to_dem("metrics.crop_samples"));
}

// [output]: stored frames, plots and progress.
void declare_output_keys(std::vector<KeySpec>& k) {
  {
    KeySpec frames = percent_list(
        "output", "frames_at", "[]", "[0, 90]",
        "Reductions at which the full grain state is stored, written in %, ascending, each at most "
        "stroke.final_reduction. Empty (the default): every 2 % from 0 to stroke.final_reduction, "
        "enough for a smooth movie (mushy plot --movie); the default case then stores 26 frames, "
        "69 kB each, 1.8 MB of its 2.3 MB results.h5 (summary.txt states it).");
    frames.example = "[\"0 %\", \"25 %\", \"50 %\"]";
    k.push_back(std::move(frames).for_orchestrator());
  }
  k.push_back(boolean("output", "plots", true, "Write PNG plots of the curves and grain snapshots.")
                  .for_orchestrator());
  k.push_back(
      boolean("output", "progress", true, "Show progress on the terminal.").for_orchestrator());
}

}  // namespace mushy::schema
