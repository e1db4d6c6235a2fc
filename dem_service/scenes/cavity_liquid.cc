#include "dem_service/scenes/cavity_liquid.h"

#include <stdexcept>
#include <string>

namespace mushy::dem {

CavityLiquid::CavityLiquid(const v1::DemSetup& setup) {
  if (!setup.liquid().has_cavity_bulk_modulus()) return;
  if (!(setup.liquid().cavity_bulk_modulus() > 0.0))
    throw std::invalid_argument("liquid.cavity_bulk_modulus must be positive");
  modulus_ = setup.liquid().cavity_bulk_modulus();
}

double CavityLiquid::add_to(v1::DemReport& r, double contact_pressure, double volume) const {
  if (!modulus_) return 0.0;
  const double p_liquid = *modulus_ * (1.0 - volume / volume0_);
  r.set_contact_pressure(contact_pressure);
  r.set_liquid_pressure(p_liquid);
  r.set_liquid_volume(volume);
  r.set_mean_interface_pressure(contact_pressure + p_liquid);
  return p_liquid;
}

void CavityLiquid::write(StateWriter& w) const {
  w.begin_section("cavity_liquid");
  w.put_bool(modulus_.has_value());
  w.put_f64(modulus_.value_or(0.0));
  w.put_f64(volume0_);
  w.end_section();
}

void CavityLiquid::read(const StateFile& file) {
  StateReader r = file.section("cavity_liquid");
  const bool has_k = r.get_bool("has_cavity_bulk_modulus");
  const double k = r.get_f64("cavity_bulk_modulus");
  const double v0 = r.get_f64("liquid_volume0");
  r.expect_end();
  if (has_k != modulus_.has_value() || (has_k && k != *modulus_))
    r.fail("written " +
           (has_k ? "with liquid.cavity_bulk_modulus = " + std::to_string(k) + " Pa"
                  : std::string("without liquid.cavity_bulk_modulus")) +
           ", but this setup has " +
           (modulus_ ? std::to_string(*modulus_) + " Pa" : std::string("none")) +
           ": resume with the case that wrote it");
  volume0_ = v0;
}

}  // namespace mushy::dem
