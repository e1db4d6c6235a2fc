#pragma once
// Everything the 3D DEM engine needs, in SI units (the orchestrator converts the case file's).
#include <cstdint>
#include <numbers>
#include <optional>
#include <string>

#include "dem_service/common/liquid_flow.h"
#include "dem_service/contact/law_registry.h"
#include "dem_service/engine3d/math3d.h"

namespace mushy::dem3d {

using dem::LawParams;

enum class LiquidKind3D { kNone, kDrag };
// kHcpQuench: the thesis's disposition (spec section 5): HCP centres, random orientations,
//   plain dynamics with all velocities zeroed every `quench_interval` steps.
// kGrowRelax: random centres, grains grown from `packing_initial_scale` to full size in
//   `packing_stages` stages, each relaxed by FIRE: random orientation at higher solid fraction
//   (the lattice imposes none of its order, and grown grains do not have to squeeze past each
//   other at full size).
enum class PackingMethod3D { kHcpQuench, kGrowRelax };
// Spheroid-spheroid geometry (spheroid kernel; spheres take the closed form):
// kCommonNormal: the thesis's alternating normals [4.9–4.15], Perram–Wertheim as its fallback;
// kPerramWertheim: the contact function maximised by safeguarded Newton (robust, cheaper).
// Both keep their per-contact warm start in the contact history; failures are counted.
enum class PairMethod3D { kCommonNormal, kPerramWertheim };

struct Engine3DParams {
  std::uint64_t seed = 1;
  // Threads of the step's loops (run.threads); 0: one (measured faster on the shipped 3D
  // cases). Results do not depend on it.
  std::uint32_t threads = 1;

  std::uint32_t count = 0;      // grains, for pack_cylinder()
  double solid_fraction = 0.0;  // of the cavity volume
  double aspect_ratio = 1.0;    // α = a / b
  double density = 0.0;         // kg/m³

  std::string normal_law = "thesis";  // linear-spring in 3D [4.18]
  std::string tangential_law = "coulomb-spring";
  LawParams laws;
  double friction = 0.1;       // μ between grains [4.19]
  double wall_friction = 0.1;  // μ between grains and walls

  PairMethod3D pair_method = PairMethod3D::kPerramWertheim;
  int contact_max_iterations = 50;  // of the iterative pair and wall methods
  double contact_tolerance = 1e-10;  // angle (common normal), λ (Perram–Wertheim), azimuth (walls)
  bool contact_secant_acceleration = true;  // common normal: secant steps on the alternation

  LiquidKind3D liquid = LiquidKind3D::kNone;
  // Drag relative to the liquid moving with the revolved cavity (liquid/cavity_flow.h), or to a
  // liquid at rest; without a profile (between dies only) at rest either way. A billet of spheres
  // applies its own drag (Billet3DParams::liquid_follows_cells).
  bool liquid_follows_cavity = true;
  dem::LiquidFlow liquid_flow = dem::LiquidFlow::kAuto;  // liquid.flow as sent, for the echo
  double liquid_viscosity = 0.0;                         // η (Pa s)
  double drag_coefficient = 6.0 * std::numbers::pi;  // [4.25]: 6π, Stokes: drag alone, no cells
  double drag_moment_coefficient = 0.0;              // [6.6]: 8π to apply; 0 = off

  // Body force per unit mass (m/s²); acts on the mass-scaled mass like every other inertia.
  Vec3 gravity;

  double safety = 0.5;              // time step = safety × critical, unless time_step is set
  std::optional<double> time_step;  // s; refused when above the critical step
  double mass_scaling = 1.0;
  double neighbour_skin = 0.5;  // fraction of the smallest minor semi-axis
  double max_overlap = 0.5;     // fraction of the minor semi-axis: beyond it the run stops

  PackingMethod3D packing = PackingMethod3D::kHcpQuench;
  std::uint64_t packing_max_steps = 2'000'000;  // packing.max_steps's default, as in 2D
  double packing_force_tolerance = 1e-3;        // max |F| / (k b) at which the packing is stable
  std::uint32_t quench_interval = 50;           // steps between velocity resets (spec section 5)
  double packing_wall_margin = 1.0;             // lattice centres keep this × a from the walls
  double packing_initial_scale = 0.5;           // kGrowRelax
  std::uint32_t packing_stages = 10;            // kGrowRelax
};

// Throws std::invalid_argument naming the parameter, its value and what is allowed.
void validate(const Engine3DParams& p);

}  // namespace mushy::dem3d
