// The keys of the FEM service: [fem], by backend and concern.
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

namespace {

// Which backend, and which process serves it.
void declare_fem_service_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("fem", "backend", {"kinematic", "dealii"},
                          "FEM backend. kinematic: prescribed cavity motion (volume-preserving "
                          "upsetting with optional barrelling), for tests and quick looks; "
                          "dealii: the rigid-viscoplastic capsule FEM [2.7] (fem.* keys below).")
                  .to_fem("backend"));
  k.push_back(optional_string("fem", "executable", "/usr/local/bin/fem_service",
                              "Path of the FEM service to start. Unset: the fem_service next to "
                              "the orchestrator.",
                              check_not_empty)
                  .for_orchestrator());
  k.push_back(optional_string("fem", "endpoint", "tcp://127.0.0.1:5555",
                              "ZeroMQ endpoint of an FEM service already running; the orchestrator "
                              "connects instead of starting a process. Excludes fem.executable.",
                              check_endpoint)
                  .for_orchestrator());
  k.push_back(optional_string("fem", "keys", "results/keys/client.keys",
                              "Client key file for the service at fem.endpoint, made with "
                              "`mushy keygen DIR` (its service.keys goes to the service's --keys). "
                              "Unset: connect without keys, which only a service started with "
                              "--insecure answers. Only with fem.endpoint.",
                              check_not_empty)
                  .for_orchestrator());
}

// kinematic backend: the prescribed cavity motion and its stand-in resistance.
void declare_fem_kinematic_keys(std::vector<KeySpec>& k) {
  k.push_back(number("fem", "barrelling", "0", "[0, 1]",
                     "kinematic backend: bulge of the side walls as a fraction of the lateral "
                     "spread (0 = straight walls).")
                  .to_fem("kinematic.barrelling"));
  k.push_back(integer("fem", "nodes_per_side", "16", "[2, 10000]",
                      "kinematic backend: interface nodes on each side of the cavity.")
                  .to_fem("kinematic.nodes_per_side"));
  k.push_back(quantity("fem", "hold_pressure", kPressure, "MPa", "20 MPa", "",
                       "kinematic backend: the magnet pressure at which the cavity keeps its "
                       "volume (what a one-way run reports). Stands for the capsule's real "
                       "resistance, which the dealii backend computes.")
                  .to_fem("kinematic.hold_pressure"));
  k.push_back(quantity("fem", "capsule_viscosity", kViscosity, "MPa*s", "1e4 MPa*s", "> 0",
                       "kinematic backend, two-way coupling: under a cavity pressure p the "
                       "cavity's volume changes at dV/dt = V0 (p - hold_pressure) / this. "
                       "Explicit coupling is stable when K dt / ((1 - phi) this) < 1 (K = "
                       "liquid.cavity_bulk_modulus, dt the increment's duration).")
                  .to_fem("kinematic.capsule_viscosity"));
}

// dealii backend: the rigid-viscoplastic capsule FEM [2.7], its material and die friction.
void declare_fem_material_keys(std::vector<KeySpec>& k) {
  k.push_back(quantity("fem", "flow_stress_constant", kPressure, "MPa", "105 MPa", "> 0",
                       "dealii: C of the capsule's flow stress C eps^n rate^m [2.7]. Thesis "
                       "(mild steel, 1000 C): 105 MPa.")
                  .to_fem("dealii.flow_stress_constant"));
  k.push_back(number("fem", "hardening_exponent", "0.1", "[0, 1)",
                     "dealii: n of the flow stress. Thesis: 0.1.")
                  .to_fem("dealii.strain_hardening_exponent"));
  k.push_back(number("fem", "strain_rate_exponent", "0.11", "(0, 1]",
                     "dealii: m of the flow stress (rate in 1/s). Thesis: 0.11.")
                  .to_fem("dealii.strain_rate_exponent"));
  k.push_back(number("fem", "strain_floor", "0.01", "(0, 1)",
                     "dealii: the effective strain is taken as at least this in the flow "
                     "stress (C eps^n is 0 at eps = 0). Unstated in the thesis.")
                  .to_fem("dealii.strain_floor"));
  k.push_back(quantity("fem", "cutoff_strain_rate", kFrequency, "1/s", "1e-3 1/s", "> 0",
                       "dealii: below this effective strain rate the material is linear-viscous "
                       "at the cut-off's stress (rigid zones). Unstated; ~1/70 of V/h here.")
                  .to_fem("dealii.cutoff_strain_rate"));
  k.push_back(number("fem", "compressibility", "1e-4", "(0, 0.1]",
                     "dealii: g of the slightly compressible formulation, eps_v^2/g [2.7] "
                     "(0.01-0.0001 in the literature).")
                  .to_fem("dealii.compressibility"));
  k.push_back(enumeration("fem", "friction_law", v1::FrictionLaw_descriptor(),
                          "dealii: die friction. friction-factor: tau = m sigma/sqrt3 with an "
                          "arctan regularisation; coulomb: tau = mu p.")
                  .to_fem("dealii.friction_law"));
  k.push_back(number("fem", "die_friction", "0.25", "[0, 2]",
                     "dealii: die-capsule friction coefficient (m or mu). Thesis: 0.25.")
                  .to_fem("dealii.friction"));
  k.push_back(number("fem", "friction_regularisation", "0.01", "(0, 1]",
                     "dealii: u0 of the arctan friction law as a fraction of the die speed.")
                  .to_fem("dealii.friction_regularisation"));
  k.push_back(quantity("fem", "die_angle", kAngle, "deg", "0 deg", "[-15, 15]",
                       "dealii: die angle theta_d, positive concave, negative convex [3.5]. "
                       "Thesis: -2 to 5 deg.")
                  .to_fem("dealii.die_angle"));
}

// dealii backend: the capsule's shape and its initial mesh.
void declare_fem_mesh_keys(std::vector<KeySpec>& k) {
  k.push_back(percent("fem", "capsule_volume_rate", "50 %", "(0, 100)",
                      "dealii: capsule volume rate zeta = Vc / (V + Vc) [3.5] with a uniform "
                      "wall; ignored when fem.wall_thickness or fem.capsule_width/height is set.")
                  .to_fem("dealii.capsule_volume_rate"));
  k.push_back(optional_quantity("fem", "wall_thickness", kLength, "mm", "2 mm", "> 0",
                                "dealii: uniform capsule wall thickness, written in mm; "
                                "overrides fem.capsule_volume_rate.")
                  .to_fem("dealii.wall_thickness"));
  k.push_back(optional_quantity("fem", "capsule_width", kLength, "mm", "14 mm", "> 0",
                                "dealii: outer capsule width (axisymmetric: diameter), mm.")
                  .to_fem("dealii.capsule_width"));
  k.push_back(optional_quantity("fem", "capsule_height", kLength, "mm", "14 mm", "> 0",
                                "dealii: outer capsule height, mm.")
                  .to_fem("dealii.capsule_height"));
  k.push_back(quantity("fem", "element_size", kLength, "mm", "0.5 mm", "> 0",
                       "dealii: edge of the initial quadrilaterals, written in mm.")
                  .to_fem("dealii.element_size"));
}

// dealii backend: when the mesh is too distorted, and how it is remeshed.
void declare_fem_remesh_keys(std::vector<KeySpec>& k) {
  k.push_back(number("fem", "min_mesh_quality", "0.05", "(0, 1)",
                     "dealii: the run stops when a cell's smallest Jacobian at a Gauss point over "
                     "its mean falls below this.")
                  .to_fem("dealii.min_mesh_quality"));
  k.push_back(number("fem", "remesh_quality", "0.3", "(0, 1)",
                     "dealii: remesh (gmsh, from the deformed boundary; the effective strain is "
                     "transferred) when the mesh quality falls below this.")
                  .to_fem("dealii.remesh_quality"));
  k.push_back(quantity("fem", "remesh_min_angle", kAngle, "deg", "15 deg", "[0, 60)",
                       "dealii: remesh when a cell's corner angle falls below this.")
                  .to_fem("dealii.remesh_min_angle"));
  k.push_back(integer("fem", "max_remeshes", "20", "[0, 1000]",
                      "dealii: remeshes allowed over the stroke; 0 = never (the run then stops "
                      "at fem.min_mesh_quality).")
                  .to_fem("dealii.max_remeshes"));
  k.push_back(number("fem", "remesh_volume_tolerance", "1e-9", "(0, 0.1)",
                     "dealii: largest relative change of the capsule or magnet volume a remesh "
                     "may cause before the run stops.")
                  .to_fem("dealii.remesh_volume_tolerance"));
  k.push_back(string("fem", "mesher", "gmsh",
                     "dealii: the gmsh executable used for remeshing (Debian package gmsh).",
                     check_not_empty)
                  .to_fem("dealii.mesher"));
}

// dealii backend: the Newton iteration and the step control.
void declare_fem_solver_keys(std::vector<KeySpec>& k) {
  k.push_back(number("fem", "velocity_tolerance", "1e-6", "(0, 0.1)",
                     "dealii: Newton stops when |dv|/|v| is below this (and the force test).")
                  .to_fem("dealii.velocity_tolerance"));
  k.push_back(number("fem", "force_tolerance", "1e-6", "(0, 0.1)",
                     "dealii: Newton stops when |R|/|f| is below this (and the velocity test).")
                  .to_fem("dealii.force_tolerance"));
  k.push_back(integer("fem", "max_iterations", "40", "[2, 1000]",
                      "dealii: Newton iterations per step before the step is cut.")
                  .to_fem("dealii.max_iterations"));
  k.push_back(integer("fem", "direct_iterations", "3", "[0, 100]",
                      "dealii: direct (secant) iterations for the first guess of a step.")
                  .to_fem("dealii.direct_iterations"));
  k.push_back(integer("fem", "max_cuts", "6", "[0, 30]",
                      "dealii: halvings of a failing step before the run stops with a message.")
                  .to_fem("dealii.max_cuts"));
  k.push_back(percent("fem", "max_reduction_step", "1 %", "(0, 10]",
                      "dealii: largest updated-Lagrangian step, as a reduction of the capsule's "
                      "height (the workpiece's, as stroke.final_reduction).")
                  .to_fem("dealii.max_reduction_step"));
}

}  // namespace

void declare_fem_keys(std::vector<KeySpec>& k) {
  declare_fem_service_keys(k);
  declare_fem_kinematic_keys(k);
  declare_fem_material_keys(k);
  declare_fem_mesh_keys(k);
  declare_fem_remesh_keys(k);
  declare_fem_solver_keys(k);
}

}  // namespace mushy::schema
