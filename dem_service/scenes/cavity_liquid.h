#pragma once
// The cavity liquid's bulk response in two-way coupling (LiquidParams.cavity_bulk_modulus): the
// sealed magnet's liquid answers its volume change with p = K (1 − V/V0), compression positive,
// uniform on the wall (no net force on a grain); V0 is its volume after packing. Both capsule
// scenes hold one; without the key it is inactive and adds nothing.
#include <optional>

#include "dem_service/state/state_file.h"
#include "mushy/v1/mushy.pb.h"

namespace mushy::dem {

class CavityLiquid {
 public:
  // Throws std::invalid_argument for a K that is not positive.
  explicit CavityLiquid(const v1::DemSetup& setup);

  bool active() const { return modulus_.has_value(); }
  const std::optional<double>& modulus() const { return modulus_; }
  // The liquid's volume after packing (m³): the reference of p = K (1 − V/V0).
  void set_reference_volume(double v0) { volume0_ = v0; }
  // With the liquid's volume now (m³): the report's contact and liquid parts, and its mean
  // interface pressure raised by the liquid's; returns the liquid's pressure (0 when inactive).
  double add_to(v1::DemReport& report, double contact_pressure, double volume) const;

  // Section "cavity_liquid" of a state file. read throws std::invalid_argument when the file
  // was written with another K than this setup's, and then changes nothing.
  void write(StateWriter& w) const;
  void read(const StateFile& file);

 private:
  std::optional<double> modulus_;  // K (Pa)
  double volume0_ = 0.0;           // V0 (m³)
};

}  // namespace mushy::dem
