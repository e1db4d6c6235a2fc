// The keys of how the services work together: [coupling] (the two-way schemes) and [transport]
// (the messages between the processes).
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [coupling]: what the DEM returns to the FEM and how two-way-implicit iterates.
void declare_coupling_keys(std::vector<KeySpec>& k) {
  k.push_back(enumeration("coupling", "pressure", {"mean", "segments"}, "mean",
                          "two-way: what the DEM returns to the FEM. mean: the mean interface "
                          "pressure; segments: a pressure per interface segment.")
                  .for_orchestrator());
  k.push_back(enumeration("coupling", "acceleration", {"constant", "aitken", "iqn-ils"}, "aitken",
                          "two-way-implicit: the update of the pressure between iterates. "
                          "constant: under-relaxation by coupling.relaxation; aitken: dynamic "
                          "relaxation (Irons-Tuck); iqn-ils: interface quasi-Newton with least "
                          "squares (Degroote 2009), for a pressure per segment.")
                  .for_orchestrator());
  k.push_back(enumeration("coupling", "predictor", {"volume-held", "previous"}, "volume-held",
                          "two-way-implicit: the first pressure of an increment. volume-held: "
                          "the pressure with which the FEM itself holds the magnet's volume over "
                          "the increment (one extra FEM solve; the stiff-liquid limit, so the "
                          "iterates start next to the answer); previous: the last increment's.")
                  .for_orchestrator());
  k.push_back(enumeration("coupling", "first_step", {"compliance", "relaxation"}, "compliance",
                          "two-way-implicit: the first update of an increment. compliance: the "
                          "Newton step 1/(1 + s) for the map's slope s = K/V_liquid x dV/dp, with "
                          "dV/dp probed by one extra FEM solve (a stiff liquid makes s huge and "
                          "any fixed relaxation overshoot); relaxation: coupling.relaxation.")
                  .for_orchestrator());
  k.push_back(number("coupling", "relaxation", "0.5", "(0, 1]",
                     "two-way-implicit: the constant relaxation factor, and the first step of "
                     "aitken and iqn-ils in each increment.")
                  .for_orchestrator());
  k.push_back(
      integer(
          "coupling", "max_iterations", "30", "[1, 1000]",
          "two-way-implicit: iterates per increment before the increment counts as not converged.")
          .for_orchestrator());
  k.push_back(number("coupling", "pressure_tolerance", "1e-2", "(0, 1)",
                     "two-way-implicit: converged when the pressure the DEM returns differs from "
                     "the one the FEM took (max over segments) by at most "
                     "coupling.pressure_abs_tolerance plus this times the pressure the FEM took "
                     "(max over segments): the error of the pressure the capsule carries, as a "
                     "fraction of it.")
                  .for_orchestrator());
  k.push_back(quantity("coupling", "pressure_abs_tolerance", kPressure, "MPa", "0.1 MPa", ">= 0",
                       "two-way-implicit: the part of the pressure tolerance that does not scale "
                       "with the pressure: the error of the capsule's pressure accepted whatever "
                       "its size (0.1 MPa: 0.5 % of a 20 MPa holding pressure). It keeps a "
                       "pressure near 0 from asking for an exact 0.")
                  .for_orchestrator());
  k.push_back(quantity("coupling", "pressure_scale", kPressure, "MPa", "1 MPa", "> 0",
                       "two-way-implicit, coupling.first_step = compliance: the compliance probe "
                       "lowers the pressure by 0.1 % of the predictor, and by at least 0.1 % of "
                       "this when the predictor is smaller.")
                  .for_orchestrator());
  k.push_back(number("coupling", "displacement_tolerance", "1e-6", "(0, 1)",
                     "two-way-implicit: ... and the interface moved less than this times "
                     "geometry.magnet_height between the last two iterates.")
                  .for_orchestrator());
  k.push_back(enumeration("coupling", "on_no_convergence", {"fail", "continue"}, "fail",
                          "two-way-implicit: an increment not converged in max_iterations stops "
                          "the run with its residual history (fail) or is accepted as it is, "
                          "counted and flagged in the results (continue).")
                  .for_orchestrator());
  k.push_back(integer("coupling", "iqn_reuse", "0", "[0, 50]",
                      "iqn-ils: earlier increments whose secant pairs are kept (0: each "
                      "increment starts afresh).")
                  .for_orchestrator());
  k.push_back(optional_quantity("coupling", "initial_pressure", kPressure, "MPa", "20 MPa", "",
                                "two-way: the pressure the FEM takes in the first increment. "
                                "Unset: the FEM's own magnet pressure at set-up, else 0.")
                  .for_orchestrator());
}

// [transport]: liveness, heartbeats, retries and message size.
void declare_transport_keys(std::vector<KeySpec>& k) {
  k.push_back(quantity("transport", "liveness", kTime, "s", "10 s", "> 0",
                       "A service silent for this long (no reply, no heartbeat) is taken for "
                       "dead; written in s.")
                  .for_orchestrator());
  k.push_back(quantity("transport", "heartbeat", kTime, "s", "0.5 s", "> 0",
                       "Interval of a service's heartbeats during a long request; must be below "
                       "transport.liveness / 4. Written in s.")
                  .for_orchestrator());
  k.push_back(integer("transport", "retries", "2", "[0, 10]",
                      "Retries of a request whose reply timed out (safe: replies are cached).")
                  .for_orchestrator());
  k.push_back(integer("transport", "max_message_size", "256", "[1, 4096]",
                      "Largest message accepted, in MiB.", "MiB")
                  .for_orchestrator());
  k.push_back(quantity("transport", "startup_timeout", kTime, "s", "20 s", "> 0",
                       "Time a started service has to answer the handshake; written in s.")
                  .for_orchestrator());
}

}  // namespace mushy::schema
