#include "dem_service/scenes/params3d.h"

#include <numbers>
#include <stdexcept>
#include <string>

#include "dem_service/scenes/contract_fields.h"

namespace mushy::dem {

dem3d::Engine3DParams engine3d_params_from(const v1::DemSetup& s) {
  dem3d::Engine3DParams p;
  common_params_from(s, p);
  const auto& g = s.grains();
  if (g.shape() != v1::GRAIN_SHAPE_SPHEROID && g.shape() != v1::GRAIN_SHAPE_SPHERE)
    throw std::invalid_argument(
        "geometry.dimension = axisymmetric has 3D grains: grains.shape must be spheroid or "
        "sphere (ellipse and disc are plane-strain shapes)");
  if (g.shape() == v1::GRAIN_SHAPE_SPHERE && g.aspect_ratio() != 1.0)
    throw std::invalid_argument("grains.shape = sphere needs grains.aspect_ratio = 1 (got " +
                                std::to_string(g.aspect_ratio()) + ")");

  const auto& c = s.contact();
  p.pair_method = pair_method_from(c.method(), dem3d::PairMethod3D::kCommonNormal,
                                   dem3d::PairMethod3D::kPerramWertheim);
  p.contact_max_iterations = static_cast<int>(c.max_iterations());
  p.contact_tolerance = c.tolerance();

  const auto& l = s.liquid();
  switch (l.model()) {
    case v1::LIQUID_MODEL_NONE:
      p.liquid = dem3d::LiquidKind3D::kNone;
      break;
    case v1::LIQUID_MODEL_DRAG:
      p.liquid = dem3d::LiquidKind3D::kDrag;  // Stokes drag [4.24, 4.25]
      break;
    case v1::LIQUID_MODEL_CELLS:
    case v1::LIQUID_MODEL_CELLS_VOLUME:
      // The billet scene applies the cells itself (Billet3D); the engine's own liquid is off.
      if (s.scene() != v1::SCENE_BILLET || g.shape() != v1::GRAIN_SHAPE_SPHERE)
        throw std::invalid_argument(
            "liquid.model = cells / cells-volume in 3D needs a billet of spheres (run.mode = "
            "none, grains.shape = sphere); a capsule of 3D grains allows none or drag");
      p.liquid = dem3d::LiquidKind3D::kNone;
      break;
    default:
      throw std::invalid_argument("liquid.model must be none, drag, cells or cells-volume");
  }
  p.liquid_viscosity = l.viscosity();
  const bool capsule = s.scene() != v1::SCENE_BILLET;
  const bool cells =
      l.model() == v1::LIQUID_MODEL_CELLS || l.model() == v1::LIQUID_MODEL_CELLS_VOLUME;
  p.liquid_flow = liquid_flow(l, capsule, cells);
  p.liquid_follows_cavity = flow_follows_cavity(p.liquid_flow, capsule);
  if (l.has_drag_coefficient()) p.drag_coefficient = l.drag_coefficient();
  if (l.has_drag_moment_coefficient()) p.drag_moment_coefficient = l.drag_moment_coefficient();

  const auto& k = s.packing();
  switch (k.method()) {
    case v1::PACKING_METHOD_GROW_RELAX:
      p.packing = dem3d::PackingMethod3D::kGrowRelax;
      break;
    case v1::PACKING_METHOD_HCP_QUENCH:
      p.packing = dem3d::PackingMethod3D::kHcpQuench;
      break;
    default:
      throw std::invalid_argument(
          "packing.method = " + contract::require_key_value(k.method(), "packing.method") +
          ": 3D grains allow hcp-quench (the thesis's disposition, spec section 5) or "
          "grow-relax");
  }
  dem3d::validate(p);
  return p;
}

double time_scaling_from(const v1::TimeParams& t) {
  // As the 2D engine checks it (schema: [1, 1e9]); no silent fallback for an unset field.
  if (!(t.time_scaling() >= 1.0))
    throw std::invalid_argument("time.time_scaling must be >= 1 (got " +
                                std::to_string(t.time_scaling()) + ")");
  return t.time_scaling();
}

}  // namespace mushy::dem
