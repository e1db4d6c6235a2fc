#pragma once
// The capsule FEM's parameters as small structs (deal.II step-44 style), SI throughout, each
// with its default and the case key it comes from. Parameters::validate() checks them all before
// any mesh is built and names the key and what is allowed.
#include <string>

namespace mushy::fem::capsule {

enum class Dimension { kPlaneStrain, kAxisymmetric };
enum class FrictionLaw { kFrictionFactor, kCoulomb };

// The capsule: an outer rectangle (plane strain) or cylinder (axisymmetric, width = diameter)
// with a centred cavity for the magnet. cavity_width = 0 is a solid block; through_hole = true
// makes the cavity run through the whole height (a ring; no magnet, no volume constraint).
struct Geometry {
  Dimension dimension = Dimension::kPlaneStrain;
  double width = 14e-3;         // m, full outer width (axisymmetric: outer diameter)
  double height = 14e-3;        // m, outer height
  double cavity_width = 10e-3;  // m, full width of the cavity (axisymmetric: diameter)
  double cavity_height = 10e-3;
  bool through_hole = false;
  double thickness = 1e-3;  // m, out-of-plane thickness (plane strain only)
};

// Flow stress sigma = C max(eps, strain_floor)^n rate^m [2.7]; below cutoff_strain_rate the
// material is treated as linear-viscous at the cut-off's stress (rigid zones).
struct Material {
  double flow_stress_constant = 105e6;  // Pa, C        (fem.flow_stress_constant)
  double hardening_exponent = 0.1;      // n            (fem.hardening_exponent)
  double rate_exponent = 0.11;          // m            (fem.strain_rate_exponent)
  double strain_floor = 0.01;           //              (fem.strain_floor)
  double cutoff_strain_rate = 1e-3;     // 1/s          (fem.cutoff_strain_rate)
  double compressibility = 1e-4;        // g [2.7]      (fem.compressibility)
};

struct Friction {
  FrictionLaw law = FrictionLaw::kFrictionFactor;  // (fem.friction_law)
  double coefficient = 0.25;                       // m or mu (fem.die_friction)
  double regularisation = 0.01;  // u0 of the arctan law as a fraction of the die speed
};

// Flat dies have angle 0; positive is concave (the gap is largest on the axis), negative convex.
struct Dies {
  double speed = 1e-3;  // m/s, upper die; the lower die is fixed
  double angle = 0.0;   // rad (fem.die_angle)
};

struct MeshParams {
  double element_size = 0.5e-3;  // m (fem.element_size)
  double min_quality = 0.05;     // stop when a cell's min/mean Gauss-point Jacobian is below
};

// Remeshing (remesher.h): triggered when the mesh quality falls below `quality` or a corner angle
// below `min_angle`, but only once the measure has also dropped to 90 % of its value right after
// the previous remesh (a kept boundary node can make a bad angle no remesh removes).
struct RemeshParams {
  double quality = 0.3;                   // (fem.remesh_quality)
  double min_angle = 0.2617993877991494;  // rad, 15 deg (fem.remesh_min_angle)
  unsigned max_remeshes = 20;             // 0 = never (fem.max_remeshes)
  double volume_tolerance = 1e-9;         // per remesh, relative (fem.remesh_volume_tolerance)
  std::string mesher = "gmsh";            // (fem.mesher)
};

struct NewtonParams {
  double velocity_tolerance = 1e-6;  // |dv| / |v|       (fem.velocity_tolerance)
  double force_tolerance = 1e-6;     // |R| / |f_int|    (fem.force_tolerance)
  unsigned max_iterations = 40;      //                  (fem.max_iterations)
  unsigned direct_iterations = 3;    // first guess      (fem.direct_iterations)
  unsigned max_cuts = 6;             // halvings of a failing step (fem.max_cuts)
  double max_reduction_step = 0.01;  // of the capsule height per step (fem.max_reduction_step)
};

struct Parameters {
  Geometry geometry;
  Material material;
  Friction friction;
  Dies dies;
  MeshParams mesh;
  RemeshParams remesh;
  NewtonParams newton;

  // Throws std::invalid_argument naming the key and the allowed range.
  void validate() const;
};

// sigma_bar(eps, rate) of Material, with the floor on eps (rate > 0).
double flow_stress(const Material& m, double strain, double strain_rate);

}  // namespace mushy::fem::capsule
