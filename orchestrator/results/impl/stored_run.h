// What a results file written by an earlier process holds, for resuming it: the checks that it
// is one, the increments complete in it, its RunInfo, and the removal of everything written
// after a given increment. Private to mushy_results; the layout is docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <vector>

#include "orchestrator/results/run_info.h"

namespace mushy::results::internal {

// Throws std::runtime_error naming h5 unless `file` is a mushy results file (root attribute
// format "mushy-results", a layout_version this library writes) whose setup was written
// (/metrics/increment has row 0).
void check_results_file(hid_t file, const std::filesystem::path& h5);

// The increments of the /metrics rows complete in every series, in order (the first is 0, the
// setup): the leading rows of /metrics/increment that are finite and increasing, cut before the
// increment of a frame or mesh the writer did not finish (the run died while writing it).
std::vector<uint64_t> complete_increments(hid_t file);

// The run's identity as stored (root attributes, /case, /case_resolved, /overrides).
RunInfo read_run_info(hid_t file);

// Removes everything of the increments after keep_through from a file whose complete increments
// up to keep_through are the first `kept_rows` rows: the later rows of /metrics,
// /interface/coords, /distribution, /crop and /coupling (datasets shrunk), the later frames and
// meshes (groups unlinked), and the groups the writer had created only after keep_through (so
// that the writer creates them again as an uninterrupted run would). Sets the root attribute
// increments to kept_rows - 1.
void remove_after(hid_t file, uint64_t keep_through, uint64_t kept_rows);

}  // namespace mushy::results::internal
