// Everything of mushy_results in one include.
#pragma once

#include "orchestrator/results/colormap.h"
#include "orchestrator/results/coupling_record.h"
#include "orchestrator/results/movie.h"
#include "orchestrator/results/plots.h"
#include "orchestrator/results/results_writer.h"
#include "orchestrator/results/resume_point.h"
#include "orchestrator/results/run_info.h"
#include "orchestrator/results/summary.h"
#include "orchestrator/results/view.h"
#include "orchestrator/results/xdmf.h"
