// PNG plots of a results file (cairo): alignment.png, snapshot_<RRR>.png per frame and, when the
// file has the series, pressure.png (any finite pressure), liquid.png (liquid cells) and
// volume.png (billet volume). Read the file after its writer is destroyed.
#pragma once

#include <filesystem>
#include <vector>

namespace mushy::results {

// Writes the plots into out_dir (created if missing) and returns the paths written.
// Snapshot names carry the reduction in whole percent, 3 digits (snapshot_025.png); a second
// frame at the same rounded reduction gets a suffix (snapshot_025_1.png).
std::vector<std::filesystem::path> write_plots(const std::filesystem::path& h5,
                                               const std::filesystem::path& out_dir);

}  // namespace mushy::results
