// `mushy view`: a ParaView Python script (view.py) beside a run's results that builds the whole
// view in one step: the grains as their true shapes coloured by |sin φ|, the interface, the FEM
// mesh coloured by effective strain, the liquid cells coloured by pressure, each a switchable
// pipeline, with camera, colour bars and axes in mm, animated over the stored reductions. Open it
// with `paraview --script=view.py`; `pvbatch view.py --png FILE` renders it headless.
#pragma once

#include <filesystem>
#include <string>

namespace mushy::results {

// Writes the XDMF sidecars (write_xdmf) and dir/view.py for dir/results.h5; returns view.py.
std::filesystem::path write_view(const std::filesystem::path& dir);

// The text of view.py for the run in dir (results.h5 and the XDMF files beside it).
std::string view_script(const std::filesystem::path& dir);

}  // namespace mushy::results
