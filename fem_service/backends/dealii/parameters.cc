#include "fem_service/backends/dealii/parameters.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace mushy::fem::capsule {
namespace {

void require(bool ok, const std::string& key, double value, const std::string& allowed) {
  if (ok) return;
  std::ostringstream s;
  s << key << " = " << value << " is not allowed: " << allowed;
  throw std::invalid_argument(s.str());
}

}  // namespace

double flow_stress(const Material& m, double strain, double strain_rate) {
  return m.flow_stress_constant * std::pow(std::max(strain, m.strain_floor), m.hardening_exponent) *
         std::pow(strain_rate, m.rate_exponent);
}

void Parameters::validate() const {
  const auto& g = geometry;
  require(g.width > 0.0, "capsule width", g.width, "must be positive");
  require(g.height > 0.0, "capsule height", g.height, "must be positive");
  require(g.thickness > 0.0, "geometry.thickness", g.thickness, "must be positive");
  require(g.cavity_width >= 0.0, "geometry.magnet_width", g.cavity_width, "must be >= 0");
  if (g.cavity_width > 0.0) {
    require(g.cavity_width < g.width, "geometry.magnet_width", g.cavity_width,
            "the magnet must be narrower than the capsule (width " + std::to_string(g.width) +
                " m); check fem.capsule_width / fem.wall_thickness");
    if (!g.through_hole) {
      require(g.cavity_height > 0.0, "geometry.magnet_height", g.cavity_height, "must be positive");
      require(g.cavity_height < g.height, "geometry.magnet_height", g.cavity_height,
              "the magnet must be lower than the capsule (height " + std::to_string(g.height) +
                  " m); check fem.capsule_height / fem.wall_thickness");
    }
  }
  const auto& m = material;
  require(m.flow_stress_constant > 0.0, "fem.flow_stress_constant", m.flow_stress_constant,
          "must be positive (Pa)");
  require(m.hardening_exponent >= 0.0 && m.hardening_exponent < 1.0, "fem.hardening_exponent",
          m.hardening_exponent, "must be in [0, 1)");
  require(m.rate_exponent > 0.0 && m.rate_exponent <= 1.0, "fem.strain_rate_exponent",
          m.rate_exponent,
          "must be in (0, 1] (a rigid-viscoplastic functional needs rate sensitivity)");
  require(m.strain_floor > 0.0 && m.strain_floor < 1.0, "fem.strain_floor", m.strain_floor,
          "must be in (0, 1)");
  require(m.cutoff_strain_rate > 0.0, "fem.cutoff_strain_rate", m.cutoff_strain_rate,
          "must be positive (1/s)");
  require(m.compressibility > 0.0 && m.compressibility <= 0.1, "fem.compressibility",
          m.compressibility, "must be in (0, 0.1]");
  require(friction.coefficient >= 0.0 &&
              friction.coefficient <= (friction.law == FrictionLaw::kFrictionFactor ? 1.0 : 2.0),
          "fem.die_friction", friction.coefficient,
          friction.law == FrictionLaw::kFrictionFactor ? "a friction factor must be in [0, 1]"
                                                       : "a Coulomb coefficient must be in [0, 2]");
  require(friction.regularisation > 0.0 && friction.regularisation <= 1.0,
          "fem.friction_regularisation", friction.regularisation, "must be in (0, 1]");
  require(dies.speed > 0.0, "stroke.die_speed", dies.speed, "must be positive");
  const double max_angle = 15.0 * std::numbers::pi / 180.0;
  require(std::abs(dies.angle) <= max_angle, "fem.die_angle (rad)", dies.angle,
          "must be within +-15 deg (the thesis studies -2 to 5 deg)");
  if (!(mesh.element_size > 0.0 && mesh.element_size <= std::min(g.width / 2, g.height))) {
    // In the key's unit, with the limit this case allows: the coarsest mesh is one element
    // across the modelled half-width (or the height).
    std::ostringstream s;
    s << "fem.element_size = " << mesh.element_size * 1e3
      << " mm is not allowed: must be positive and at most "
      << std::min(g.width / 2, g.height) * 1e3 << " mm, the smaller of the capsule's half-width ("
      << g.width / 2 * 1e3 << " mm) and height (" << g.height * 1e3 << " mm)";
    throw std::invalid_argument(s.str());
  }
  require(mesh.min_quality > 0.0 && mesh.min_quality < 1.0, "fem.min_mesh_quality",
          mesh.min_quality, "must be in (0, 1)");
  require(remesh.quality > mesh.min_quality && remesh.quality < 1.0, "fem.remesh_quality",
          remesh.quality, "must be in (fem.min_mesh_quality, 1)");
  require(remesh.min_angle >= 0.0 && remesh.min_angle < std::numbers::pi / 3,
          "fem.remesh_min_angle", remesh.min_angle, "must be in [0, 60 deg) (rad)");
  require(remesh.volume_tolerance > 0.0 && remesh.volume_tolerance < 0.1,
          "fem.remesh_volume_tolerance", remesh.volume_tolerance, "must be in (0, 0.1)");
  if (remesh.max_remeshes > 0 && remesh.mesher.empty())
    throw std::invalid_argument(
        "fem.mesher is empty: name the gmsh executable, or set "
        "fem.max_remeshes = 0");
  const auto& n = newton;
  require(n.velocity_tolerance > 0.0 && n.velocity_tolerance < 0.1, "fem.velocity_tolerance",
          n.velocity_tolerance, "must be in (0, 0.1)");
  require(n.force_tolerance > 0.0 && n.force_tolerance < 0.1, "fem.force_tolerance",
          n.force_tolerance, "must be in (0, 0.1)");
  require(n.max_iterations >= 2, "fem.max_iterations", n.max_iterations, "must be >= 2");
  require(n.max_reduction_step > 0.0 && n.max_reduction_step <= 0.1, "fem.max_reduction_step",
          n.max_reduction_step, "must be in (0, 10 %]");
}

}  // namespace mushy::fem::capsule
