// The packed state's report in a results file (/setup: grain count, dimension, /setup/packing)
// and what the services took (/setup/parameters/{fem,dem}: one string attribute per case key,
// the services' SetupReply.parameters as they echoed them).
// Private to mushy_results; layout in docs/results_layout.md.
#pragma once

#include <hdf5.h>

#include "mushy/v1/mushy.pb.h"

namespace mushy::results::internal {

// Writes /setup from the services' setup replies (a service that echoed nothing, e.g. no FEM in
// run.mode = none, has no parameters group).
void write_setup_group(hid_t file, const mushy::v1::SetupReply& fem,
                       const mushy::v1::SetupReply& dem);

}  // namespace mushy::results::internal
