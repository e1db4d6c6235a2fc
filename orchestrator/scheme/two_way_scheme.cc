#include "orchestrator/scheme/two_way_scheme.h"

#include <cmath>
#include <stdexcept>

namespace mushy::orchestrator {

v1::SetupReply TwoWayScheme::set_up(StrokeServices& s) {
  v1::SetupReply r = FemScheme::set_up(s);
  const auto& i0 = r.interface();
  segments_ = static_cast<std::size_t>(i0.segments_size() / 2);
  const double p0 = settings_.coupling.initial_pressure.value_or(
      i0.has_magnet_pressure() ? i0.magnet_pressure() : 0.0);
  pressure_.assign(settings_.coupling.per_segment ? segments_ : 1, p0);
  returned_ = pressure_;
  return r;
}

const std::vector<double>* TwoWayScheme::taken(const ResumeFrom& from, std::uint32_t k) const {
  if (k <= from.pressures.size() && !from.pressures[k - 1].empty()) return &from.pressures[k - 1];
  throw std::runtime_error("resume: results.h5 has no coupling pressure for increment " +
                           std::to_string(k));
}

std::string TwoWayScheme::resume(StrokeServices& s, const ResumeFrom& from,
                                 const std::vector<v1::InterfaceState>& recorded) {
  std::string note = FemScheme::resume(s, from, recorded);
  if (!from.checkpoint.taken.empty()) {
    pressure_ = from.checkpoint.taken;
    returned_ = from.checkpoint.returned;
  }
  return note;
}

std::vector<double> TwoWayScheme::returned_pressure(const v1::DemReport& r) const {
  std::vector<double> y;
  if (settings_.coupling.per_segment) {
    if (static_cast<std::size_t>(r.segment_pressure_size()) != segments_)
      throw std::runtime_error("the DEM returned " + std::to_string(r.segment_pressure_size()) +
                               " segment pressures for an interface of " +
                               std::to_string(segments_) +
                               " segments (coupling.pressure = segments needs one per segment)");
    y.assign(r.segment_pressure().begin(), r.segment_pressure().end());
  } else {
    y.push_back(r.mean_interface_pressure());
  }
  for (double v : y)
    if (!std::isfinite(v))
      throw std::runtime_error("the DEM returned a pressure that is not finite");
  return y;
}

}  // namespace mushy::orchestrator
