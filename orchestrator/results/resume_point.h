// Where an interrupted run can be resumed from: what its results file holds (read_resume_point),
// the other half being ResultsWriter::reopen.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "orchestrator/results/run_info.h"

namespace mushy::results {

struct ResumePoint {
  RunInfo info;                 // as stored (case_text, overrides, mode, seed, ...)
  std::uint32_t completed = 0;  // last complete increment in the file (0 = setup only)
  std::string status;           // root attribute status
  // Per increment 1..completed with a coupling record: the pressure the FEM took (empty vector
  // for increments without one). Index 0 is increment 1.
  std::vector<std::vector<double>> pressures;
};

// Throws std::runtime_error naming the file and the reason when it is not a mushy results file
// with a setup (missing, not HDF5, no format "mushy-results", no /metrics/increment).
ResumePoint read_resume_point(const std::filesystem::path& h5);

}  // namespace mushy::results
