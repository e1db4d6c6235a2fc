#include "orchestrator/scheme/fem_scheme.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mushy::orchestrator {

FemScheme::FemScheme(const Case& c, const RunSettings& settings)
    : case_(c), settings_(settings), magnet_height_(c.quantity("geometry.magnet_height")) {}

std::string FemScheme::fem_backend(const StrokeServices& s) const {
  return s.fem()->hello().backend();
}

v1::SetupReply FemScheme::set_up(StrokeServices& s) {
  return s.fem_setup(make_fem_setup(case_));
}

std::string FemScheme::resume(StrokeServices& s, const ResumeFrom& from,
                              const std::vector<v1::InterfaceState>& recorded) {
  const std::uint32_t kc = from.checkpoint.increment;
  double worst_all = 0.0;
  for (std::uint32_t k = 1; k <= kc; ++k) {
    s.set_increment(k);
    s.stage("fem_advance (re-advancing the recorded increments)");
    s.status("resume: FEM increment " + std::to_string(k) + "/" + std::to_string(kc));
    const v1::InterfaceState i = s.fem_advance(k, taken(from, k));
    const v1::InterfaceState& r = recorded.at(k - 1);
    double worst = i.coords_size() == r.coords_size() ? 0.0 : INFINITY;
    for (int j = 0; j < i.coords_size() && j < r.coords_size(); ++j)
      worst = std::max(worst, std::abs(i.coords(j) - r.coords(j)));
    worst_all = std::max(worst_all, worst);
    // The kinematic backend reproduces its increments exactly; the deal.II solver's
    // save/restore (implicit iterates) reproduces them to round-off.
    if (!(worst <= 1e-9 * magnet_height_))
      throw std::runtime_error(
          "resume: the FEM did not reproduce recorded increment " + std::to_string(k) +
          " (largest node difference " + std::to_string(worst) +
          " m): the backend, its build or its inputs changed since the run was started");
  }
  char b[160];
  std::snprintf(b, sizeof b, " (the FEM re-advanced to it, largest node difference %.3g m)",
                worst_all);
  return b;
}

}  // namespace mushy::orchestrator
