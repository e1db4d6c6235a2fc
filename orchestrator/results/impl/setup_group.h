// The packed state's report in a results file (/setup: grain count, dimension, /setup/packing).
// Private to mushy_results; layout in docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include "mushy/v1/mushy.pb.h"

namespace mushy::results::internal {

// Writes /setup from the DEM's setup reply.
void write_setup_group(hid_t file, const mushy::v1::SetupReply& dem);

}  // namespace mushy::results::internal
