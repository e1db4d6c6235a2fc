#include "dem_service/liquid/cells/liquid_parameters.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace mushy::dem::liquid {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("liquid parameters: " + what);
}

}  // namespace

void LiquidParameters::validate() const {
  require(std::isfinite(viscosity) && viscosity >= 0.0,
          "viscosity must be finite and >= 0 (Pa s), got " + std::to_string(viscosity));
  require(std::isfinite(density) && density > 0.0,
          "density must be finite and > 0 (kg/m^3), got " + std::to_string(density));
  require(reynolds_limit > 0.0 && reynolds_limit < 3.70,
          "reynolds_limit must be in (0, 3.70): the Oseen denominator vanishes at 3.70, got " +
              std::to_string(reynolds_limit));
  require(min_angle_deg >= 0.0 && min_angle_deg < 60.0,
          "min_angle_deg must be in [0, 60), got " + std::to_string(min_angle_deg));
  require(max_angle_deg > 60.0 && max_angle_deg <= 180.0,
          "max_angle_deg must be in (60, 180], got " + std::to_string(max_angle_deg));
  require(height_ratio_min >= 0.0 && height_ratio_min < 1.0,
          "height_ratio_min must be in [0, 1), got " + std::to_string(height_ratio_min));
  require(height_ratio_max > 1.0,
          "height_ratio_max must be > 1, got " + std::to_string(height_ratio_max));
  require(std::isfinite(alpha_radius_factor) && alpha_radius_factor > 0.0,
          "alpha_radius_factor must be > 0, got " + std::to_string(alpha_radius_factor));
  require(std::isfinite(atmospheric_pressure),
          "atmospheric_pressure must be finite, got " + std::to_string(atmospheric_pressure));
  require(exchange_sweeps >= 0 && exchange_sweeps <= 1000,
          "exchange_sweeps must be in [0, 1000], got " + std::to_string(exchange_sweeps));
  require(std::isfinite(pressure_time) && pressure_time >= 0.0,
          "pressure_time must be finite and >= 0 (s; 0: once per step, as the thesis), got " +
              std::to_string(pressure_time));
  require(
      min_reference_fraction > 0.0 && min_reference_fraction <= 1.0,
      "min_reference_fraction must be in (0, 1], got " + std::to_string(min_reference_fraction));
  require(std::isfinite(bulk_modulus) && bulk_modulus >= 0.0,
          "bulk_modulus must be finite and >= 0 (Pa), got " + std::to_string(bulk_modulus));
  require(model != PressureModel::kVolumeConstancy || bulk_modulus > 0.0,
          "bulk_modulus must be > 0 with the volume-constancy model");
  require(std::isfinite(global_bulk_modulus) && global_bulk_modulus >= 0.0,
          "global_bulk_modulus must be finite and >= 0 (Pa; 0: off), got " +
              std::to_string(global_bulk_modulus));
  require(cavitation_pressure > 0.0,
          "cavitation_pressure must be > 0 (Pa; infinity: no bound), got " +
              std::to_string(cavitation_pressure));
  require(drag_coefficient_3d > 0.0,
          "drag_coefficient_3d must be > 0 (6: Stokes, 4: the scan), got " +
              std::to_string(drag_coefficient_3d));
  require(std::isfinite(thickness) && thickness > 0.0,
          "thickness must be > 0 (m), got " + std::to_string(thickness));
}

}  // namespace mushy::dem::liquid
