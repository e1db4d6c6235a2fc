#pragma once
// What the two-way schemes share (explicit, implicit): the pressure the FEM takes next and the
// DEM's last answer, one value (coupling.pressure = mean) or one per interface segment.
#include "orchestrator/coupling/pressure_residual.h"
#include "orchestrator/scheme/fem_scheme.h"

namespace mushy::orchestrator {

class TwoWayScheme : public FemScheme {
 public:
  using FemScheme::FemScheme;
  // The first increment's pressure: the case's, else the FEM's own at set-up, else 0.
  v1::SetupReply set_up(StrokeServices& s) override;
  // After the FEM: the DEM's last answer and the last accepted pressure, from the checkpoint.
  std::string resume(StrokeServices& s, const ResumeFrom& from,
                     const std::vector<v1::InterfaceState>& recorded) override;

 protected:
  const std::vector<double>* taken(const ResumeFrom& from, std::uint32_t k) const override;
  // The pressure the DEM returned, as coupling.pressure asks (mean or per segment).
  std::vector<double> returned_pressure(const v1::DemReport& r) const;

  std::vector<double> pressure_;  // what the FEM takes next (implicit: the predictor)
  std::vector<double> returned_;  // the DEM's last answer
  std::size_t segments_ = 0;      // interface segments
};

}  // namespace mushy::orchestrator
