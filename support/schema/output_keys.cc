// The keys of what a run measures and writes: [metrics], [output].
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [metrics]: the alignment grid and the crop loss [3.1].
void declare_metrics_keys(std::vector<KeySpec>& k) {
  k.push_back(integer_list("metrics", "grid", "[4, 4]", 2, "[1, 1000]",
                           "Cells [nx, ny] of the alignment distribution over the magnet."));
  k.push_back(integer("metrics", "crop_samples", "400", "[16, 100000]",
                      "Horizontal lines sampled by the largest-rectangle search of the crop "
                      "loss C [3.1]."));
}

// [output]: stored frames, plots and progress.
void declare_output_keys(std::vector<KeySpec>& k) {
  k.push_back(percent_list("output", "frames_at", "[\"0 %\", \"25 %\", \"50 %\"]", "[0, 90]",
                           "Reductions at which the full grain state is stored, written in %, "
                           "ascending, each at most stroke.final_reduction."));
  k.push_back(
      boolean("output", "plots", true, "Write PNG plots of the curves and grain snapshots."));
  k.push_back(boolean("output", "progress", true, "Show progress on the terminal."));
}

}  // namespace mushy::schema
