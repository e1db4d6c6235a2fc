// The keys of the DEM service: [dem], [grains], [contact], [time], [packing] (the liquid has
// its own file, liquid_keys.cc).
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [dem]: which process serves the DEM.
void declare_dem_keys(std::vector<KeySpec>& k) {
  k.push_back(optional_string("dem", "executable", "/usr/local/bin/dem_service",
                              "Path of the DEM service to start. Unset: the dem_service next to "
                              "the orchestrator.",
                              check_not_empty)
                  .for_orchestrator());
  k.push_back(optional_string("dem", "endpoint", "tcp://127.0.0.1:5556",
                              "ZeroMQ endpoint of a DEM service already running; the orchestrator "
                              "connects instead of starting a process. Excludes dem.executable.",
                              check_endpoint)
                  .for_orchestrator());
  k.push_back(optional_string("dem", "keys", "results/keys/client.keys",
                              "Client key file for the service at dem.endpoint, made with "
                              "`mushy keygen DIR` (its service.keys goes to the service's --keys). "
                              "Unset: connect without keys, which only a service started with "
                              "--insecure answers. Only with dem.endpoint.",
                              check_not_empty)
                  .for_orchestrator());
}

// [grains]: shape, number, solid fraction and density of the grains.
void declare_grains_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("grains", "shape", v1::GrainShape_descriptor(),
                          "Grain shape. Plane strain: ellipse (the thesis's elliptical grains "
                          "[2.1]) or disc (circles, grains.aspect_ratio = 1). Axisymmetric (3D "
                          "grains): spheroid (prolate, [4.1]) or sphere (grains.aspect_ratio = 1).")
                  .to_dem("grains.shape"));
  k.push_back(integer("grains", "count", "500", "[1, 10000000]",
                      "Number of grains n. Thesis: 500 (ch. 2, 3).")
                  .to_dem("grains.count"));
  k.push_back(
      percent("grains", "solid_fraction", "80 %", "(0, 95]",
              "Solid fraction psi: grain area / cavity area, written in %. Thesis: 65-87 %.")
          .to_dem("grains.solid_fraction"));
  k.push_back(number("grains", "aspect_ratio", "2", "[1, 20]",
                     "Aspect ratio alpha = a/b of the grains (major / minor semi-axis). "
                     "Thesis: 2, 2.5, 2.9.")
                  .to_dem("grains.aspect_ratio"));
  k.push_back(quantity("grains", "density", kDensity, "g/mm^3", "0.00786 g/mm^3", "> 0",
                       "Density of the solid grains, written in g/mm^3. Thesis: 0.00786 g/mm^3.")
                  .to_dem("grains.density"));
}

// [contact]: contact detection and the normal and tangential laws [2.3]-[2.5].
void declare_contact_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("contact", "method", v1::ContactMethod_descriptor(),
                          "Contact detection between ellipses. common-normal: the thesis's "
                          "alternating-normal iteration [2.3]; perram-wertheim: the PW contact "
                          "function with a bracketed Newton (robust).")
                  .to_dem("contact.method"));
  k.push_back(
      enumeration(
          "contact", "normal_law", v1::ContactNormalLaw_descriptor(), "thesis",
          "Normal contact law (registered name). thesis: the thesis's law of the scene's "
          "dimension, thesis-half-spring in plane strain [2.2] and linear-spring in 3D [4.18]. "
          "thesis-half-spring: F_n = ½ K_n δ per element, and ½ K_t [2.4]. linear-spring: F_n = "
          "K_n δ, and K_t [4.20]. Both with the dashpot of contact.normal_damping_ratio.")
          .to_dem("contact.normal_law"));
  k.push_back(enumeration("contact", "tangential_law", v1::ContactTangentialLaw_descriptor(),
                          "Tangential contact law (registered name). coulomb-spring: a spring "
                          "capped by Coulomb friction [2.5]; frictionless: no tangential force.")
                  .to_dem("contact.tangential_law"));
  k.push_back(quantity("contact", "normal_stiffness", kStiffness, "MN/mm", "65 MN/mm", "> 0",
                       "Normal contact stiffness K_n, written in MN/mm. Thesis: 65 MN/mm. In plane "
                       "strain per mm of thickness: a slice of geometry.thickness t gets "
                       "K_n t / 1 mm, as its mass and drag scale with t.")
                  .to_dem("contact.normal_stiffness"));
  k.push_back(quantity("contact", "tangential_stiffness", kStiffness, "MN/mm", "15 MN/mm", ">= 0",
                       "Tangential contact stiffness K_t, written in MN/mm. Thesis: 15 MN/mm. In "
                       "plane strain per mm of thickness, as contact.normal_stiffness.")
                  .to_dem("contact.tangential_stiffness"));
  k.push_back(number("contact", "stiffness_scaling", "1", "(0, 1]",
                     "Factor on K_n and K_t: softer springs allow a longer time step (the "
                     "critical one grows as 1/sqrt(factor)) and cost overlap, which the summary "
                     "and results.h5 report (max_overlap, mean_overlap). 1: the springs as given.")
                  .to_dem_by_hook("contact.normal_stiffness")
                  .to_dem_by_hook("contact.tangential_stiffness"));
  k.push_back(number("contact", "friction", "0.1", "[0, 10]",
                     "Coulomb friction coefficient mu between grains. Thesis: 0.1.")
                  .to_dem("contact.friction"));
  k.push_back(number("contact", "wall_friction", "0.1", "[0, 10]",
                     "Coulomb friction coefficient between a grain and the capsule interface.")
                  .to_dem("contact.wall_friction"));
  k.push_back(number("contact", "normal_damping_ratio", "0.3", "[0, 1]",
                     "Normal contact damping C_n as a fraction of critical. Unstated in the "
                     "thesis (models.md section 9).")
                  .to_dem("contact.normal_damping_ratio"));
  k.push_back(
      number("contact", "tangential_damping_ratio", "0.3", "[0, 1]",
             "Tangential contact damping C_t as a fraction of critical. Unstated in the thesis.")
          .to_dem("contact.tangential_damping_ratio"));
  k.push_back(integer("contact", "max_iterations", "50", "[1, 1000]",
                      "Iteration limit of the contact-geometry iteration.")
                  .to_dem("contact.max_iterations"));
  k.push_back(
      number("contact", "tolerance", "1e-10", "(0, 0.01]",
             "Convergence tolerance of the contact-geometry iteration (radians / relative).")
          .to_dem("contact.tolerance"));
}

// [time]: the DEM time step, mass and time scaling, neighbour lists.
void declare_time_keys(std::vector<KeySpec>& k) {
  k.push_back(number("time", "safety", "0.5", "(0, 1]",
                     "Time step as a fraction of the critical one, when time.time_step is unset.")
                  .to_dem("time.safety"));
  k.push_back(optional_quantity("time", "time_step", kTime, "s", "1e-7 s", "> 0",
                                "Fixed DEM time step, written in s. Unset: time.safety x the "
                                "critical time step. Rejected if above the critical one.")
                  .to_dem("time.time_step"));
  k.push_back(number("time", "mass_scaling", "1e8", "[1, 1e20]",
                     "Factor on grain mass and inertia, for quasi-static runs.")
                  .to_dem("time.mass_scaling"));
  k.push_back(number("time", "time_scaling", "1", "[1, 1e9]",
                     "The DEM clock runs this much faster than the FEM's (quasi-static runs).")
                  .to_dem("time.time_scaling"));
  k.push_back(number("time", "neighbour_skin", "0.5", "(0, 10]",
                     "Verlet skin of the neighbour lists, as a fraction of the minor semi-axis.")
                  .to_dem("time.neighbour_skin"));
  k.push_back(
      number(
          "time", "max_overlap", "0.5", "(0, 1]",
          "Largest overlap allowed, as a fraction of the minor semi-axis; beyond it the run stops.")
          .to_dem("time.max_overlap"));
  // The quasi-static watch (orchestrator/quasi_static_watch.h): the orchestrator compares the
  // inertial number the DEM reports per increment; I <= 1e-3 is quasi-static (GDR MiDi 2004).
  KeySpec max_inertial =
      number("time", "max_inertial_number", "1e-3", "> 0",
             "Largest inertial number I = strain rate x grain size x sqrt(density x "
             "time.mass_scaling / pressure) an increment may reach (1e-3: the quasi-static "
             "bound); beyond it time.on_inertial_excess acts. Unset: no check (the summary "
             "still says whether the run stayed below 1e-3).")
          .for_orchestrator();
  max_inertial.default_kind = DefaultKind::kUnset;  // no check unless asked
  max_inertial.default_text.clear();
  k.push_back(std::move(max_inertial));
  k.push_back(enumeration("time", "on_inertial_excess", {"warn", "error"}, "warn",
                          "When an increment's inertial number exceeds time.max_inertial_number. "
                          "warn: say so once and go on; error: stop the run there (every "
                          "finished increment stays in results.h5, its status says why).")
                  .for_orchestrator());
}

// [packing]: how the initial packing is made and settled.
void declare_packing_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("packing", "method", v1::PackingMethod_descriptor(),
                          "Initial packing. grow-relax: grains grow in stages with relaxation "
                          "(robust at high psi and alpha; in 3D random orientation at higher "
                          "psi); random-relax: the thesis's 2D random placement and relaxation; "
                          "hcp-quench (3D): the thesis's chapter 4 disposition, hexagonal "
                          "close-packed centres, random orientations, velocities zeroed every "
                          "packing.quench_interval steps (spec section 5).")
                  .to_dem("packing.method"));
  k.push_back(integer("packing", "max_steps", "2000000", "[1, 1e9]",
                      "Bound on the relaxation steps of the packing.")
                  .to_dem("packing.max_steps"));
  k.push_back(number("packing", "force_tolerance", "1e-3", "(0, 1]",
                     "The packing is stable when max |F| / (K_n r) is below this.")
                  .to_dem("packing.force_tolerance"));
  k.push_back(number("packing", "initial_scale", "0.5", "(0, 1]",
                     "grow-relax: grains start at this fraction of their size.")
                  .to_dem("packing.initial_scale"));
  k.push_back(integer("packing", "growth_stages", "10", "[1, 1000]",
                      "grow-relax: stages from packing.initial_scale to full size.")
                  .to_dem("packing.growth_stages"));
  k.push_back(integer("packing", "quench_interval", "50", "[1, 1000000]",
                      "random-relax, hcp-quench: steps between velocity resets. Thesis: 50.")
                  .to_dem("packing.quench_interval"));
  k.push_back(integer("packing", "settle_steps", "1000", "[0, 1000000000]",
                      "3D billet: steps with the dies fixed after the packing's side wall is "
                      "removed, velocities zeroed every packing.quench_interval steps, before "
                      "the liquid cells take their reference volumes (our addition; 0 = none).")
                  .to_dem("packing.settle_steps"));
}

}  // namespace mushy::schema
