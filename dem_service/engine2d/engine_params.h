#pragma once
// Everything the 2D DEM engine needs, in SI units (the case file's units are converted by the
// orchestrator; see cases/README.md for the keys and their defaults).
#include <cstdint>
#include <optional>
#include <string>

#include "dem_service/common/liquid_flow.h"
#include "dem_service/contact/law_registry.h"
#include "dem_service/engine2d/shape_kernels.h"
#include "dem_service/liquid/cells/liquid_parameters.h"

namespace mushy::dem {

enum class GrainShape { kEllipse, kDisc };
enum class LiquidKind { kNone, kDrag, kCells, kCellsVolume };
// capsule: the grains are inside the FEM interface polygon; billet: after packing in the given
// outline, only two flat dies hold them (the sides are free).
enum class SceneKind { kCapsule, kBillet };
enum class PackingMethod { kGrowRelax, kRandomRelax };

// Plane strain: contact.normal_stiffness and contact.tangential_stiffness are the springs of a
// slice this thick (the thesis's unit thickness in its millimetres: K_n = 65 MN/mm per mm); a
// slice of thickness t gets K · t / kStiffnessThickness (engine.cc), as its mass, drag and wall
// area scale with t. The 3D engine takes them as they are.
inline constexpr double kStiffnessThickness = 1e-3;  // m

struct EngineParams {
  std::uint64_t seed = 1;
  SceneKind scene = SceneKind::kCapsule;

  GrainShape shape = GrainShape::kEllipse;
  std::uint32_t count = 0;
  double solid_fraction = 0.0;  // of the cavity area
  double aspect_ratio = 1.0;    // α
  double density = 0.0;         // kg/m³
  double thickness = 1e-3;      // m, plane-strain slice: scales every force, no kinematics

  PairMethod method = PairMethod::kCommonNormal;
  GeometryOptions geometry;
  std::string normal_law = "thesis";  // thesis-half-spring in 2D [2.2]
  std::string tangential_law = "coulomb-spring";
  LawParams laws;  // stiffnesses per kStiffnessThickness of slice (above)
  double friction = 0.1;
  double wall_friction = 0.1;

  LiquidKind liquid = LiquidKind::kDrag;
  // liquid.flow as sent (echoed) and what it resolves to in the scene: the drag [2.6] on the
  // velocity relative to the liquid moving with the capsule's cavity (liquid/cavity_flow.h), the
  // cells' drag [5.5] relative to the liquid moving with the liquid cells
  // (liquid/cells/cell_liquid_velocity.h), else relative to a liquid at rest (the thesis as
  // written). The scene sets both from the contract; the C++ default of the cells' is at rest.
  LiquidFlow liquid_flow = LiquidFlow::kAuto;
  bool liquid_follows_cavity = true;
  bool liquid_follows_cells = false;
  double liquid_density = 0.0;
  double liquid_viscosity = 0.0;
  double reynolds_limit = 1.0;
  // Liquid cells (kCells, kCellsVolume), models.md section 6.
  double bulk_modulus = 0.0;         // Pa, kCellsVolume
  double min_angle = 10.0;           // degrees
  double max_angle = 170.0;          // degrees
  bool alpha_shape_surface = false;  // free surface by alpha shape instead of flood fill
  double alpha_radius_factor = 2.0;
  double atmospheric_pressure = 0.0;  // Pa gauge
  // s: the [5.1] increments per unit time (liquid::LiquidParameters::pressure_time); 0: per step.
  double pressure_time = liquid::LiquidParameters{}.pressure_time;

  double safety = 0.5;
  std::optional<double> time_step;  // s; must not exceed the critical step
  double mass_scaling = 1.0;
  double time_scaling = 1.0;
  double neighbour_skin = 0.5;  // fraction of the minor semi-axis
  double max_overlap = 0.5;     // fraction of the minor semi-axis

  PackingMethod packing = PackingMethod::kGrowRelax;
  std::uint64_t packing_max_steps = 2'000'000;
  double packing_force_tolerance = 1e-3;
  double packing_initial_scale = 0.5;
  std::uint32_t packing_stages = 10;
  std::uint32_t quench_interval = 50;  // packing.quench_interval: steps between velocity resets

  // Threads of the step's loops (run.threads); 0: the cores this process may use
  // (ThreadPool::usable_cores). Results do not depend on it.
  std::uint32_t threads = 1;

  std::uint32_t grid_nx = 4, grid_ny = 4;
  std::uint32_t crop_samples = 400;
};

// Throws std::invalid_argument naming the parameter, its value and what is allowed.
void validate(const EngineParams& p);

}  // namespace mushy::dem
