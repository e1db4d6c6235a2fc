// The keys of the liquid phase of the DEM: [liquid] (drag [2.6], cells [5.1]-[5.7], [6.1]-[6.7]).
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [liquid]: the liquid model, its properties and the liquid cells.
void declare_liquid_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("liquid", "model", v1::LiquidModel_descriptor(), "drag",
                          "Liquid model. none: dry grains; drag: Oseen drag of the liquid on "
                          "each grain [2.6]; cells: Delaunay liquid cells with the thesis's "
                          "pressure model [5.1-5.7] (discs); cells-volume: the same plus a bulk "
                          "response of each cell to its volume change (liquid.bulk_modulus).")
                  .to_dem("liquid.model"));
  k.push_back(quantity("liquid", "density", kDensity, "g/mm^3", "0.0069 g/mm^3", "> 0",
                       "Density of the liquid phase, written in g/mm^3. Thesis: 0.0069 g/mm^3.")
                  .to_dem("liquid.density"));
  k.push_back(quantity("liquid", "viscosity", kViscosity, "mPa*s", "8 mPa*s", "> 0",
                       "Dynamic viscosity of the liquid, written in mPa*s. Thesis: 8 mPa*s.")
                  .to_dem("liquid.viscosity"));
  k.push_back(number("liquid", "reynolds_limit", "1.0", "(0, 3.5]",
                     "Grain Reynolds number above which the Oseen log term is frozen (the "
                     "guard of [2.6]).")
                  .to_dem("liquid.reynolds_limit"));
  k.push_back(quantity("liquid", "bulk_modulus", kPressure, "MPa", "10 MPa", ">= 0",
                       "cells-volume: bulk modulus K of the liquid cells, P += -K dV/V, written in "
                       "MPa. Our choice (the thesis has no volume constancy); a stiffer liquid "
                       "keeps the volume better and needs a smaller time step.")
                  .to_dem("liquid.bulk_modulus"));
  k.push_back(
      optional_quantity(
          "liquid", "cavity_bulk_modulus", kPressure, "MPa", "2000 MPa", "> 0",
          "Capsule scenes: the magnet's liquid as one body resisting volume change, p = K (1 - "
          "V/V0) with V the cavity minus the grains, added to the grains' contact pressure on the "
          "interface (what two-way coupling feeds the FEM). Unset: no bulk response.")
          .to_dem("liquid.cavity_bulk_modulus"));
  k.push_back(
      quantity("liquid", "min_angle", kAngle, "deg", "10 deg", "[0, 60]",
               "Liquid cells: triangles with an angle below this are dropped. Thesis: 10 deg.")
          .to_dem("liquid.min_angle"));
  k.push_back(
      quantity("liquid", "max_angle", kAngle, "deg", "170 deg", "[90, 180]",
               "Liquid cells: triangles with an angle above this are dropped. Thesis: 170 deg.")
          .to_dem("liquid.max_angle"));
  k.push_back(
      enumeration("liquid", "flow", v1::LiquidFlow_descriptor(), "auto",
                  "What the drag acts relative to. cavity: the liquid moves with the sealed "
                  "capsule, its velocity the mean-value interpolation of the interface's (exact "
                  "for an affine motion of the cavity; capsules only); cells: the liquid moves "
                  "with the liquid cells, at each grain the affine fit of its cell neighbours' "
                  "velocities (exact for an affine motion of the grains; needs liquid.model = "
                  "cells or cells-volume); at-rest: a liquid at rest, as [2.6], [4.25], [5.5] and "
                  "[6.5] are written, which pulls the grains back against the motion of the "
                  "whole magnet; auto: cavity in a capsule, cells in a billet with liquid cells, "
                  "else at-rest.")
          .to_dem("liquid.flow"));
  k.push_back(enumeration("liquid", "free_surface", v1::FreeSurface_descriptor(), "flood-fill",
                          "Liquid cells on the outside. flood-fill: cells reachable from outside "
                          "through dropped cells (the thesis); alpha-shape: also drop cells "
                          "whose circumradius exceeds liquid.alpha_radius_factor grain radii.")
                  .to_dem("liquid.free_surface"));
  k.push_back(number("liquid", "alpha_radius_factor", "2.0", "(0, 100]",
                     "alpha-shape: the alpha radius in mean grain radii.")
                  .to_dem("liquid.alpha_radius_factor"));
  k.push_back(quantity("liquid", "global_bulk_modulus", kPressure, "MPa", "0 MPa", ">= 0",
                       "3D billet, cells-volume: the billet's liquid as one body, P += -K_g (L - "
                       "L0)/L0 on every liquid cell for the change of its whole liquid volume L "
                       "(what holds the billet's volume; the per-cell term alone does not). 0: "
                       "off. cases/billet_spheres_3d.toml uses 1e7 MPa.")
                  .to_dem("liquid.global_bulk_modulus"));
  k.push_back(optional_quantity("liquid", "cavitation_pressure", kPressure, "MPa", "100 MPa", "> 0",
                                "3D billet: a cell's pressure is not below minus this (the "
                                "liquid cavitates). Unset: no bound.")
                  .to_dem("liquid.cavitation_pressure"));
  KeySpec drag =
      number("liquid", "drag_coefficient", "12.566370614359172", "(0, 100]",
             "3D drag [4.25], [6.5]: F_f = -c eta r v. Unset: the scene decides: 6 pi = 18.85 "
             "(Stokes) where the drag is the whole liquid force (liquid.model = drag), 4 pi = "
             "12.57 (Stokes's shear part) with liquid cells, whose pressure force F_p [6.7] is the "
             "other 2 pi. Set it to override either.")
          .to_dem("liquid.drag_coefficient");
  drag.default_kind = DefaultKind::kUnset;  // the scene's choice, above
  drag.default_text.clear();
  k.push_back(std::move(drag));
  k.push_back(enumeration("liquid", "viscous_moment", {"auto", "on", "off"},
                          "3D viscous moment [6.6] M = -8 pi eta r^3 omega. auto: on for the "
                          "billet (thesis ch. 6), off in a capsule (ch. 4 has none).")
                  .to_dem_by_hook("liquid.drag_moment_coefficient"));
  k.push_back(integer("liquid", "update_interval", "1", "[1, 100000]",
                      "3D billet: DEM steps per liquid-cell update. 1: every step (the "
                      "thesis); larger is faster, the pressure held between updates.")
                  .to_dem("liquid.update_interval"));
  k.push_back(
      quantity(
          "liquid", "pressure_time", kTime, "s", "1e-5 s", ">= 0",
          "Liquid cells: the [5.1]/[6.1] increments and the [5.2]/[6.2] exchange are integrated "
          "per unit time, dP/dt = (thesis update - P) / this time, so the pressures do not depend "
          "on the DEM time step (nor so on time.safety or the mass scaling). It is the step at "
          "which the thesis's per-step update gives the same pressures; the default is the billet "
          "cases' step at time.safety 0.3. 0: the thesis's literal reading, once per DEM step "
          "whatever the step (the pressures then depend on it).")
          .to_dem("liquid.pressure_time"));
  k.push_back(quantity("liquid", "atmospheric_pressure", kPressure, "MPa", "0 MPa", "",
                       "Gauge pressure held by the cells on the free surface, written in MPa.")
                  .to_dem("liquid.atmospheric_pressure"));
}

}  // namespace mushy::schema
