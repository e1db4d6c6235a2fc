#include "support/case_schema.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace mushy {
namespace internal {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

double parse_bound(std::string_view t) {
  t = trim(t);
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    throw std::logic_error("case schema: bad range bound '" + std::string(t) + "'");
  }
  return v;
}

// Ranges are declared as they are read: "(0, 95]", "[1, 100000]", "> 0", ">= 0", "" (any),
// with bounds in the key's display unit; `factor` converts them to SI.
Range interval(std::string_view text, double factor) {
  Range r;
  text = trim(text);
  if (text.empty()) return r;
  if (text.starts_with(">=")) {
    r.lo = parse_bound(text.substr(2)) * factor;
  } else if (text.starts_with(">")) {
    r.lo = parse_bound(text.substr(1)) * factor;
    r.lo_open = true;
  } else if (text.starts_with("<=")) {
    r.hi = parse_bound(text.substr(2)) * factor;
  } else if (text.starts_with("<")) {
    r.hi = parse_bound(text.substr(1)) * factor;
    r.hi_open = true;
  } else {
    const auto comma = text.find(',');
    if (comma == std::string_view::npos || text.size() < 5 ||
        (text.front() != '(' && text.front() != '[') ||
        (text.back() != ')' && text.back() != ']')) {
      throw std::logic_error("case schema: bad range '" + std::string(text) + "'");
    }
    r.lo_open = text.front() == '(';
    r.hi_open = text.back() == ')';
    r.lo = parse_bound(text.substr(1, comma - 1)) * factor;
    r.hi = parse_bound(text.substr(comma + 1, text.size() - comma - 2)) * factor;
  }
  return r;
}

std::string quoted(std::string_view s) {
  std::string q = "\"";  // built by appending: GCC 12 warns falsely (-Wrestrict) on "x" + str
  q += s;
  q += '"';
  return q;
}

KeySpec base(std::string section, std::string name, KeyKind kind, std::string help) {
  KeySpec k;
  k.section = std::move(section);
  k.name = std::move(name);
  k.kind = kind;
  k.help = std::move(help);
  return k;
}

KeySpec quantity(std::string section, std::string name, Dimension dim, std::string unit,
                 std::string dflt, std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kQuantity, std::move(help));
  k.dim = dim;
  k.unit_factor = parse_unit(unit).factor;
  k.unit = std::move(unit);
  k.default_text = quoted(dflt);
  k.example = k.default_text;
  k.range = interval(range, k.unit_factor);
  return k;
}

KeySpec optional_quantity(std::string section, std::string name, Dimension dim, std::string unit,
                          std::string example, std::string_view range, std::string help) {
  KeySpec k = quantity(std::move(section), std::move(name), dim, std::move(unit),
                       std::move(example), range, std::move(help));
  k.default_kind = DefaultKind::kUnset;
  k.default_text.clear();
  return k;
}

KeySpec percent(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help) {
  KeySpec k = quantity(std::move(section), std::move(name), dims::kPercent, "%", std::move(dflt),
                       range, std::move(help));
  k.kind = KeyKind::kPercent;
  return k;
}

KeySpec number(std::string section, std::string name, std::string dflt, std::string_view range,
               std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kNumber, std::move(help));
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.range = interval(range, 1.0);
  return k;
}

KeySpec integer(std::string section, std::string name, std::string dflt, std::string_view range,
                std::string help, std::string unit_note = "") {
  KeySpec k = number(std::move(section), std::move(name), std::move(dflt), range, std::move(help));
  k.kind = KeyKind::kInteger;
  k.unit_note = std::move(unit_note);
  return k;
}

KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kEnum, std::move(help));
  k.default_text = quoted(allowed.front());  // the first allowed value is the default
  k.example = k.default_text;
  k.allowed = std::move(allowed);
  return k;
}

KeySpec enumeration(std::string section, std::string name, std::vector<std::string> allowed,
                    std::string dflt, std::string help) {
  KeySpec k = enumeration(std::move(section), std::move(name), std::move(allowed), std::move(help));
  k.default_text = quoted(dflt);
  k.example = k.default_text;
  return k;
}

KeySpec boolean(std::string section, std::string name, bool dflt, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kBool, std::move(help));
  k.default_text = dflt ? "true" : "false";
  k.example = k.default_text;
  return k;
}

KeySpec string(std::string section, std::string name, std::string dflt, std::string help,
               std::function<std::string(const std::string&)> check) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kString, std::move(help));
  k.default_text = quoted(dflt);
  k.example = k.default_text;
  k.check = std::move(check);
  return k;
}

KeySpec optional_string(std::string section, std::string name, std::string example,
                        std::string help, std::function<std::string(const std::string&)> check) {
  KeySpec k = string(std::move(section), std::move(name), std::move(example), std::move(help),
                     std::move(check));
  k.default_kind = DefaultKind::kUnset;
  k.default_text.clear();
  return k;
}

KeySpec percent_list(std::string section, std::string name, std::string dflt,
                     std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kPercentList, std::move(help));
  k.dim = dims::kPercent;
  k.unit = "%";
  k.unit_factor = 0.01;
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.range = interval(range, k.unit_factor);
  return k;
}

KeySpec integer_list(std::string section, std::string name, std::string dflt, std::size_t length,
                     std::string_view range, std::string help) {
  KeySpec k = base(std::move(section), std::move(name), KeyKind::kIntegerList, std::move(help));
  k.default_text = std::move(dflt);
  k.example = k.default_text;
  k.list_length = length;
  k.range = interval(range, 1.0);
  return k;
}

std::string check_not_empty(const std::string& s) {
  return s.empty() ? "must not be empty" : "";
}

// A run name becomes a folder name: keep it portable.
std::string check_run_name(const std::string& s) {
  if (s.empty()) return "must not be empty";
  for (const char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (!ok) {
      return std::string("contains '") + c +
             "'; use letters, digits, '-', '_' and '.' (it names the results folder)";
    }
  }
  if (s == "." || s == "..") return "must not be '.' or '..'";
  return "";
}

std::string check_endpoint(const std::string& s) {
  for (std::string_view scheme : {"tcp://", "ipc://", "inproc://"}) {
    if (s.starts_with(scheme) && s.size() > scheme.size()) return "";
  }
  return "must be a ZeroMQ endpoint such as 'tcp://127.0.0.1:5555' or 'ipc:///tmp/fem'";
}

std::vector<KeySpec> build_schema() {
  using namespace dims;
  std::vector<KeySpec> k;
  // ---------------------------------------------------------------- run
  {
    KeySpec name = string("run", "name", "",
                          "Name of the run; its results go to <output_dir>/<name>/. "
                          "Default: the case file's name without its extension.",
                          check_run_name);
    name.default_kind = DefaultKind::kFileStem;
    name.default_text.clear();
    name.example = "\"upsetting-80\"";
    k.push_back(std::move(name));
  }
  k.push_back(integer("run", "seed", "1", ">= 0",
                      "Seed of the random grain packing; the same seed gives the same grains."));
  k.push_back(enumeration(
      "run", "mode",
      {"one-way", "two-way-explicit", "two-way-implicit", "none", "fem-only", "replay"},
      "Coupling mode. one-way: the FEM drives and the DEM follows the "
      "recorded interface (the thesis's method). two-way-explicit: per increment the FEM "
      "advances under the pressure the DEM last returned, then the DEM follows (needs "
      "liquid.cavity_bulk_modulus). two-way-implicit: each increment iterated until pressure "
      "and interface agree (coupling.* keys). none: no capsule, a billet "
      "of geometry.magnet_width x magnet_height upset directly between flat "
      "dies at stroke.die_speed; only the DEM runs (thesis ch. 5). fem-only: "
      "the capsule FEM alone (no grains), e.g. to design a capsule. replay: the DEM follows the "
      "interfaces recorded in run.replay_from (no FEM is started)."));
  k.push_back(boolean("run", "pipeline", true,
                      "one-way: solve FEM increment k+1 while the DEM follows increment k (both "
                      "processes busy on two cores); the DEM's results are those of false."));
  k.push_back(optional_string("run", "replay_from", "results/plane_strain_capsule/results.h5",
                              "run.mode = replay: the results.h5 of an earlier one-way run whose "
                              "interfaces the DEM follows (same stroke.increments).",
                              check_not_empty));
  k.push_back(
      string("run", "output_dir", "results",
             "Folder in which the run's folder is made (relative to the working directory).",
             check_not_empty));
  // ---------------------------------------------------------------- geometry
  k.push_back(enumeration("geometry", "dimension", {"plane-strain", "axisymmetric"},
                          "Dimension of the scene. plane-strain: a 2D slice of given thickness; "
                          "axisymmetric: a cylindrical capsule and magnet (magnet_width is the "
                          "diameter; until the 3D grains reach the DEM service, run.mode = "
                          "fem-only)."));
  k.push_back(quantity("geometry", "magnet_width", kLength, "mm", "10 mm", "> 0",
                       "Initial width w of the magnet (the capsule's cavity), written in mm. "
                       "Unstated in the thesis (models.md section 9); h/w = 1 there."));
  k.push_back(quantity("geometry", "magnet_height", kLength, "mm", "10 mm", "> 0",
                       "Initial height h of the magnet, written in mm."));
  k.push_back(quantity("geometry", "thickness", kLength, "mm", "1 mm", "> 0",
                       "Out-of-plane thickness of the plane-strain slice, written in mm."));
  // ---------------------------------------------------------------- stroke
  k.push_back(percent("stroke", "final_reduction", "50 %", "(0, 90]",
                      "Final height reduction of the magnet, dh/h, written in %. Thesis: 50 % "
                      "(ch. 2), 35 % (ch. 3)."));
  k.push_back(quantity("stroke", "die_speed", kSpeed, "mm/s", "1 mm/s", "> 0",
                       "Speed of the upper die (the lower die is fixed), written in mm/s. "
                       "Unstated in the thesis; the flow stress's strain-rate term needs it."));
  k.push_back(
      integer("stroke", "increments", "50", "[1, 100000]",
              "FEM increments over the stroke; the DEM follows the interface between them."));
  // ---------------------------------------------------------------- fem
  k.push_back(enumeration("fem", "backend", {"kinematic", "dealii"},
                          "FEM backend. kinematic: prescribed cavity motion (volume-preserving "
                          "upsetting with optional barrelling), for tests and quick looks; "
                          "dealii: the rigid-viscoplastic capsule FEM [2.7] (fem.* keys below)."));
  k.push_back(optional_string("fem", "executable", "/usr/local/bin/fem_service",
                              "Path of the FEM service to start. Unset: the fem_service next to "
                              "the orchestrator.",
                              check_not_empty));
  k.push_back(optional_string("fem", "endpoint", "tcp://127.0.0.1:5555",
                              "ZeroMQ endpoint of an FEM service already running; the orchestrator "
                              "connects instead of starting a process. Excludes fem.executable.",
                              check_endpoint));
  k.push_back(number("fem", "barrelling", "0", "[0, 1]",
                     "kinematic backend: bulge of the side walls as a fraction of the lateral "
                     "spread (0 = straight walls)."));
  k.push_back(integer("fem", "nodes_per_side", "16", "[2, 10000]",
                      "kinematic backend: interface nodes on each side of the cavity."));
  k.push_back(quantity("fem", "hold_pressure", kPressure, "MPa", "20 MPa", "",
                       "kinematic backend: the magnet pressure at which the cavity keeps its "
                       "volume (what a one-way run reports). Stands for the capsule's real "
                       "resistance, which the dealii backend computes."));
  k.push_back(quantity("fem", "capsule_viscosity", kViscosity, "MPa*s", "1e4 MPa*s", "> 0",
                       "kinematic backend, two-way coupling: under a cavity pressure p the "
                       "cavity's volume changes at dV/dt = V0 (p - hold_pressure) / this. "
                       "Explicit coupling is stable when K dt / ((1 - phi) this) < 1 (K = "
                       "liquid.cavity_bulk_modulus, dt the increment's duration)."));
  // dealii backend: the rigid-viscoplastic capsule FEM [2.7].
  k.push_back(quantity("fem", "flow_stress_constant", kPressure, "MPa", "105 MPa", "> 0",
                       "dealii: C of the capsule's flow stress C eps^n rate^m [2.7]. Thesis "
                       "(mild steel, 1000 C): 105 MPa."));
  k.push_back(number("fem", "hardening_exponent", "0.1", "[0, 1)",
                     "dealii: n of the flow stress. Thesis: 0.1."));
  k.push_back(number("fem", "strain_rate_exponent", "0.11", "(0, 1]",
                     "dealii: m of the flow stress (rate in 1/s). Thesis: 0.11."));
  k.push_back(number("fem", "strain_floor", "0.01", "(0, 1)",
                     "dealii: the effective strain is taken as at least this in the flow "
                     "stress (C eps^n is 0 at eps = 0). Unstated in the thesis."));
  k.push_back(quantity("fem", "cutoff_strain_rate", kFrequency, "1/s", "1e-3 1/s", "> 0",
                       "dealii: below this effective strain rate the material is linear-viscous "
                       "at the cut-off's stress (rigid zones). Unstated; ~1/70 of V/h here."));
  k.push_back(number("fem", "compressibility", "1e-4", "(0, 0.1]",
                     "dealii: g of the slightly compressible formulation, eps_v^2/g [2.7] "
                     "(0.01-0.0001 in the literature)."));
  k.push_back(enumeration("fem", "friction_law", {"friction-factor", "coulomb"},
                          "dealii: die friction. friction-factor: tau = m sigma/sqrt3 with an "
                          "arctan regularisation; coulomb: tau = mu p."));
  k.push_back(number("fem", "die_friction", "0.25", "[0, 2]",
                     "dealii: die-capsule friction coefficient (m or mu). Thesis: 0.25."));
  k.push_back(number("fem", "friction_regularisation", "0.01", "(0, 1]",
                     "dealii: u0 of the arctan friction law as a fraction of the die speed."));
  k.push_back(quantity("fem", "die_angle", kAngle, "deg", "0 deg", "[-15, 15]",
                       "dealii: die angle theta_d, positive concave, negative convex [3.5]. "
                       "Thesis: -2 to 5 deg."));
  k.push_back(percent("fem", "capsule_volume_rate", "50 %", "(0, 100)",
                      "dealii: capsule volume rate zeta = Vc / (V + Vc) [3.5] with a uniform "
                      "wall; ignored when fem.wall_thickness or fem.capsule_width/height is set."));
  k.push_back(optional_quantity("fem", "wall_thickness", kLength, "mm", "2 mm", "> 0",
                                "dealii: uniform capsule wall thickness, written in mm; "
                                "overrides fem.capsule_volume_rate."));
  k.push_back(optional_quantity("fem", "capsule_width", kLength, "mm", "14 mm", "> 0",
                                "dealii: outer capsule width (axisymmetric: diameter), mm."));
  k.push_back(optional_quantity("fem", "capsule_height", kLength, "mm", "14 mm", "> 0",
                                "dealii: outer capsule height, mm."));
  k.push_back(quantity("fem", "element_size", kLength, "mm", "0.5 mm", "> 0",
                       "dealii: edge of the initial quadrilaterals, written in mm."));
  k.push_back(number("fem", "min_mesh_quality", "0.05", "(0, 1)",
                     "dealii: the run stops when a cell's smallest Jacobian at a Gauss point over "
                     "its mean falls below "
                     "this."));
  k.push_back(number("fem", "remesh_quality", "0.3", "(0, 1)",
                     "dealii: remesh (gmsh, from the deformed boundary; the effective strain is "
                     "transferred) when the mesh quality falls below this."));
  k.push_back(quantity("fem", "remesh_min_angle", kAngle, "deg", "15 deg", "[0, 60)",
                       "dealii: remesh when a cell's corner angle falls below this."));
  k.push_back(integer("fem", "max_remeshes", "20", "[0, 1000]",
                      "dealii: remeshes allowed over the stroke; 0 = never (the run then stops "
                      "at fem.min_mesh_quality)."));
  k.push_back(number("fem", "remesh_volume_tolerance", "1e-9", "(0, 0.1)",
                     "dealii: largest relative change of the capsule or magnet volume a remesh "
                     "may cause before the run stops."));
  k.push_back(string("fem", "mesher", "gmsh",
                     "dealii: the gmsh executable used for remeshing (Debian package gmsh).",
                     check_not_empty));
  k.push_back(number("fem", "velocity_tolerance", "1e-6", "(0, 0.1)",
                     "dealii: Newton stops when |dv|/|v| is below this (and the force test)."));
  k.push_back(number("fem", "force_tolerance", "1e-6", "(0, 0.1)",
                     "dealii: Newton stops when |R|/|f| is below this (and the velocity test)."));
  k.push_back(integer("fem", "max_iterations", "40", "[2, 1000]",
                      "dealii: Newton iterations per step before the step is cut."));
  k.push_back(integer("fem", "direct_iterations", "3", "[0, 100]",
                      "dealii: direct (secant) iterations for the first guess of a step."));
  k.push_back(integer("fem", "max_cuts", "6", "[0, 30]",
                      "dealii: halvings of a failing step before the run stops with a message."));
  k.push_back(percent("fem", "max_reduction_step", "1 %", "(0, 10]",
                      "dealii: largest updated-Lagrangian step, as capsule height reduction."));
  // ---------------------------------------------------------------- dem
  k.push_back(optional_string("dem", "executable", "/usr/local/bin/dem_service",
                              "Path of the DEM service to start. Unset: the dem_service next to "
                              "the orchestrator.",
                              check_not_empty));
  k.push_back(optional_string("dem", "endpoint", "tcp://127.0.0.1:5556",
                              "ZeroMQ endpoint of a DEM service already running; the orchestrator "
                              "connects instead of starting a process. Excludes dem.executable.",
                              check_endpoint));
  // ---------------------------------------------------------------- grains
  k.push_back(enumeration("grains", "shape", {"ellipse", "disc", "spheroid", "sphere"},
                          "Grain shape. Plane strain: ellipse (the thesis's elliptical grains "
                          "[2.1]) or disc (circles, grains.aspect_ratio = 1). Axisymmetric (3D "
                          "grains): spheroid (prolate, [4.1]) or sphere (grains.aspect_ratio = "
                          "1)."));
  k.push_back(integer("grains", "count", "500", "[1, 10000000]",
                      "Number of grains n. Thesis: 500 (ch. 2, 3)."));
  k.push_back(percent("grains", "solid_fraction", "80 %", "(0, 95]",
                      "Solid fraction psi: grain area / cavity area, written in %. Thesis: "
                      "65-87 %."));
  k.push_back(number("grains", "aspect_ratio", "2", "[1, 20]",
                     "Aspect ratio alpha = a/b of the grains (major / minor semi-axis). "
                     "Thesis: 2, 2.5, 2.9."));
  k.push_back(quantity("grains", "density", kDensity, "g/mm^3", "0.00786 g/mm^3", "> 0",
                       "Density of the solid grains, written in g/mm^3. Thesis: 0.00786 g/mm^3."));
  // ---------------------------------------------------------------- contact
  k.push_back(enumeration("contact", "method", {"common-normal", "perram-wertheim"},
                          "Contact detection between ellipses. common-normal: the thesis's "
                          "alternating-normal iteration [2.3]; perram-wertheim: the PW contact "
                          "function with a bracketed Newton (robust)."));
  k.push_back(enumeration("contact", "normal_law", {"thesis-half-spring"},
                          "Normal contact law (registered name). thesis-half-spring: [2.4]."));
  k.push_back(enumeration("contact", "tangential_law", {"coulomb-spring"},
                          "Tangential contact law (registered name). coulomb-spring: a spring "
                          "capped by Coulomb friction [2.5]."));
  k.push_back(quantity("contact", "normal_stiffness", kStiffness, "MN/mm", "65 MN/mm", "> 0",
                       "Normal contact stiffness K_n, written in MN/mm. Thesis: 65 MN/mm."));
  k.push_back(quantity("contact", "tangential_stiffness", kStiffness, "MN/mm", "15 MN/mm", ">= 0",
                       "Tangential contact stiffness K_t, written in MN/mm. Thesis: 15 MN/mm."));
  k.push_back(number("contact", "friction", "0.1", "[0, 10]",
                     "Coulomb friction coefficient mu between grains. Thesis: 0.1."));
  k.push_back(number("contact", "wall_friction", "0.1", "[0, 10]",
                     "Coulomb friction coefficient between a grain and the capsule interface."));
  k.push_back(number("contact", "normal_damping_ratio", "0.3", "[0, 1]",
                     "Normal contact damping C_n as a fraction of critical. Unstated in the "
                     "thesis (models.md section 9)."));
  k.push_back(number("contact", "tangential_damping_ratio", "0.3", "[0, 1]",
                     "Tangential contact damping C_t as a fraction of critical. Unstated in the "
                     "thesis."));
  k.push_back(integer("contact", "max_iterations", "50", "[1, 1000]",
                      "Iteration limit of the contact-geometry iteration."));
  k.push_back(number("contact", "tolerance", "1e-10", "(0, 0.01]",
                     "Convergence tolerance of the contact-geometry iteration (radians / "
                     "relative)."));
  // ---------------------------------------------------------------- liquid
  k.push_back(enumeration("liquid", "model", {"none", "drag", "cells", "cells-volume"}, "drag",
                          "Liquid model. none: dry grains; drag: Oseen drag of the liquid on "
                          "each grain [2.6]; cells: Delaunay liquid cells with the thesis's "
                          "pressure model [5.1-5.7] (discs); cells-volume: the same plus a bulk "
                          "response of each cell to its volume change (liquid.bulk_modulus)."));
  k.push_back(quantity("liquid", "density", kDensity, "g/mm^3", "0.0069 g/mm^3", "> 0",
                       "Density of the liquid phase, written in g/mm^3. Thesis: 0.0069 g/mm^3."));
  k.push_back(quantity("liquid", "viscosity", kViscosity, "mPa*s", "8 mPa*s", "> 0",
                       "Dynamic viscosity of the liquid, written in mPa*s. Thesis: 8 mPa*s."));
  k.push_back(number("liquid", "reynolds_limit", "1.0", "(0, 3.5]",
                     "Grain Reynolds number above which the Oseen log term is frozen (the "
                     "guard of [2.6])."));
  k.push_back(quantity("liquid", "bulk_modulus", kPressure, "MPa", "10 MPa", ">= 0",
                       "cells-volume: bulk modulus K of the liquid cells, P += -K dV/V, written in "
                       "MPa. Our choice (the thesis has no volume constancy); a stiffer liquid "
                       "keeps the volume better and needs a smaller time step."));
  k.push_back(optional_quantity(
      "liquid", "cavity_bulk_modulus", kPressure, "MPa", "2000 MPa", "> 0",
      "Capsule scenes: the magnet's liquid as one body resisting volume change, p = K (1 - V/V0) "
      "with V the cavity minus the grains, added to the grains' contact pressure on the "
      "interface (what two-way coupling feeds the FEM). Unset: no bulk response."));
  k.push_back(quantity("liquid", "min_angle", kAngle, "deg", "10 deg", "[0, 60]",
                       "Liquid cells: triangles with an angle below this are dropped. Thesis: 10 "
                       "deg."));
  k.push_back(quantity("liquid", "max_angle", kAngle, "deg", "170 deg", "[90, 180]",
                       "Liquid cells: triangles with an angle above this are dropped. Thesis: "
                       "170 deg."));
  k.push_back(enumeration("liquid", "free_surface", {"flood-fill", "alpha-shape"}, "flood-fill",
                          "Liquid cells on the outside. flood-fill: cells reachable from outside "
                          "through dropped cells (the thesis); alpha-shape: also drop cells "
                          "whose circumradius exceeds liquid.alpha_radius_factor grain radii."));
  k.push_back(number("liquid", "alpha_radius_factor", "2.0", "(0, 100]",
                     "alpha-shape: the alpha radius in mean grain radii."));
  k.push_back(quantity("liquid", "global_bulk_modulus", kPressure, "MPa", "0 MPa", ">= 0",
                       "3D billet, cells-volume: the billet's liquid as one body, P += -K_g (L - "
                       "L0)/L0 on every liquid cell for the change of its whole liquid volume L "
                       "(what holds the billet's volume; the per-cell term alone does not). 0: "
                       "off. cases/billet_spheres_3d.toml uses 1e7 MPa."));
  k.push_back(optional_quantity("liquid", "cavitation_pressure", kPressure, "MPa", "100 MPa", "> 0",
                                "3D billet: a cell's pressure is not below minus this (the "
                                "liquid cavitates). Unset: no bound."));
  k.push_back(number("liquid", "drag_coefficient", "18.84955592153876", "(0, 100]",
                     "3D drag [4.25], [6.5]: F = -c eta r v. 6 pi = 18.85 (Stokes, the default) "
                     "or 4 pi = 12.57 as the scan of the thesis reads."));
  k.push_back(enumeration("liquid", "viscous_moment", {"auto", "on", "off"},
                          "3D viscous moment [6.6] M = -8 pi eta r^3 omega. auto: on for the "
                          "billet (thesis ch. 6), off in a capsule (ch. 4 has none)."));
  k.push_back(integer("liquid", "update_interval", "1", "[1, 100000]",
                      "3D billet: DEM steps per liquid-cell update. 1: every step (the "
                      "thesis); larger is faster, the pressure held between updates."));
  k.push_back(quantity("liquid", "atmospheric_pressure", kPressure, "MPa", "0 MPa", "",
                       "Gauge pressure held by the cells on the free surface, written in MPa."));
  // ---------------------------------------------------------------- time
  k.push_back(number("time", "safety", "0.5", "(0, 1]",
                     "Time step as a fraction of the critical one, when time.time_step is unset."));
  k.push_back(optional_quantity("time", "time_step", kTime, "s", "1e-7 s", "> 0",
                                "Fixed DEM time step, written in s. Unset: time.safety x the "
                                "critical time step. Rejected if above the critical one."));
  k.push_back(number("time", "mass_scaling", "1e8", "[1, 1e20]",
                     "Factor on grain mass and inertia, for quasi-static runs."));
  k.push_back(number("time", "time_scaling", "1", "[1, 1e9]",
                     "The DEM clock runs this much faster than the FEM's (quasi-static runs)."));
  k.push_back(number("time", "neighbour_skin", "0.5", "(0, 10]",
                     "Verlet skin of the neighbour lists, as a fraction of the minor semi-axis."));
  k.push_back(number("time", "max_overlap", "0.5", "(0, 1]",
                     "Largest overlap allowed, as a fraction of the minor semi-axis; beyond it "
                     "the run stops."));
  // ---------------------------------------------------------------- packing
  k.push_back(enumeration("packing", "method", {"grow-relax", "random-relax", "hcp-quench"},
                          "Initial packing. grow-relax: grains grow in stages with relaxation "
                          "(robust at high psi and alpha; in 3D random orientation at higher "
                          "psi); random-relax: the thesis's 2D random placement and relaxation; "
                          "hcp-quench (3D): the thesis's chapter 4 disposition, hexagonal "
                          "close-packed centres, random orientations, velocities zeroed every "
                          "packing.quench_interval steps (spec section 5)."));
  k.push_back(integer("packing", "max_steps", "2000000", "[1, 1e9]",
                      "Bound on the relaxation steps of the packing."));
  k.push_back(number("packing", "force_tolerance", "1e-3", "(0, 1]",
                     "The packing is stable when max |F| / (K_n r) is below this."));
  k.push_back(number("packing", "initial_scale", "0.5", "(0, 1]",
                     "grow-relax: grains start at this fraction of their size."));
  k.push_back(integer("packing", "growth_stages", "10", "[1, 1000]",
                      "grow-relax: stages from packing.initial_scale to full size."));
  k.push_back(integer("packing", "quench_interval", "50", "[1, 1000000]",
                      "hcp-quench: steps between the velocity resets. Thesis: 50."));
  k.push_back(integer("packing", "settle_steps", "1000", "[0, 1000000000]",
                      "3D billet: steps with the dies fixed after the packing's side wall is "
                      "removed, velocities zeroed every packing.quench_interval steps, before "
                      "the liquid cells take their reference volumes (our addition; 0 = none)."));
  // ---------------------------------------------------------------- metrics
  k.push_back(integer_list("metrics", "grid", "[4, 4]", 2, "[1, 1000]",
                           "Cells [nx, ny] of the alignment distribution over the magnet."));
  k.push_back(integer("metrics", "crop_samples", "400", "[16, 100000]",
                      "Horizontal lines sampled by the largest-rectangle search of the crop "
                      "loss C [3.1]."));
  // ---------------------------------------------------------------- output
  {
    KeySpec frames = percent_list(
        "output", "frames_at", "[]", "[0, 90]",
        "Reductions at which the full grain state is stored, written in %, ascending, each at "
        "most stroke.final_reduction. Empty (the default): every 2 % from 0 to "
        "stroke.final_reduction, enough for a smooth movie (mushy plot --movie); the default case "
        "then stores 26 frames, 69 kB each, 1.8 MB of its 2.3 MB results.h5 (summary.txt states "
        "it).");
    frames.example = "[\"0 %\", \"25 %\", \"50 %\"]";
    k.push_back(std::move(frames));
  }
  k.push_back(
      boolean("output", "plots", true, "Write PNG plots of the curves and grain snapshots."));
  k.push_back(boolean("output", "progress", true, "Show progress on the terminal."));
  // ---------------------------------------------------------------- coupling
  k.push_back(enumeration("coupling", "pressure", {"mean", "segments"}, "mean",
                          "two-way: what the DEM returns to the FEM. mean: the mean interface "
                          "pressure; segments: a pressure per interface segment."));
  k.push_back(enumeration("coupling", "acceleration", {"constant", "aitken", "iqn-ils"}, "aitken",
                          "two-way-implicit: the update of the pressure between iterates. "
                          "constant: under-relaxation by coupling.relaxation; aitken: dynamic "
                          "relaxation (Irons-Tuck); iqn-ils: interface quasi-Newton with least "
                          "squares (Degroote 2009), for a pressure per segment."));
  k.push_back(enumeration("coupling", "predictor", {"volume-held", "previous"}, "volume-held",
                          "two-way-implicit: the first pressure of an increment. volume-held: "
                          "the pressure with which the FEM itself holds the magnet's volume over "
                          "the increment (one extra FEM solve; the stiff-liquid limit, so the "
                          "iterates start next to the answer); previous: the last increment's."));
  k.push_back(enumeration("coupling", "first_step", {"compliance", "relaxation"}, "compliance",
                          "two-way-implicit: the first update of an increment. compliance: the "
                          "Newton step 1/(1 + s) for the map's slope s = K/V_liquid x dV/dp, with "
                          "dV/dp probed by one extra FEM solve (a stiff liquid makes s huge and "
                          "any fixed relaxation overshoot); relaxation: coupling.relaxation."));
  k.push_back(number("coupling", "relaxation", "0.5", "(0, 1]",
                     "two-way-implicit: the constant relaxation factor, and the first step of "
                     "aitken and iqn-ils in each increment."));
  k.push_back(integer("coupling", "max_iterations", "30", "[1, 1000]",
                      "two-way-implicit: iterates per increment before the increment counts as "
                      "not converged."));
  k.push_back(number("coupling", "pressure_tolerance", "1e-2", "(0, 1)",
                     "two-way-implicit: converged when the pressure the DEM returns differs from "
                     "the one the FEM took (max over segments) by less than this times the size "
                     "of the DEM's pressure: the largest of |p|, its two parts (contacts, liquid) "
                     "and coupling.pressure_scale. The net pressure is a difference of the parts "
                     "and is resolved only relative to them; the DEM's response to sub-micrometre "
                     "changes of the wall is chaotic, which leaves a floor of 1e-3 to 1e-2 in "
                     "the quasi-static cases (bench/coupling_runs.py)."));
  k.push_back(quantity("coupling", "pressure_scale", kPressure, "MPa", "1 MPa", "> 0",
                       "two-way-implicit: the pressure below which pressure_tolerance is taken "
                       "as absolute (tolerance x scale)."));
  k.push_back(number("coupling", "displacement_tolerance", "1e-6", "(0, 1)",
                     "two-way-implicit: ... and the interface moved less than this times "
                     "geometry.magnet_height between the last two iterates."));
  k.push_back(enumeration("coupling", "on_no_convergence", {"fail", "continue"}, "fail",
                          "two-way-implicit: an increment not converged in max_iterations stops "
                          "the run with its residual history (fail) or is accepted as it is, "
                          "counted and flagged in the results (continue)."));
  k.push_back(integer("coupling", "iqn_reuse", "0", "[0, 50]",
                      "iqn-ils: earlier increments whose secant pairs are kept (0: each "
                      "increment starts afresh)."));
  k.push_back(optional_quantity("coupling", "initial_pressure", kPressure, "MPa", "20 MPa", "",
                                "two-way: the pressure the FEM takes in the first increment. "
                                "Unset: the FEM's own magnet pressure at set-up, else 0."));
  // ---------------------------------------------------------------- transport
  k.push_back(quantity("transport", "liveness", kTime, "s", "10 s", "> 0",
                       "A service silent for this long (no reply, no heartbeat) is taken for "
                       "dead; written in s."));
  k.push_back(quantity("transport", "heartbeat", kTime, "s", "0.5 s", "> 0",
                       "Interval of a service's heartbeats during a long request; must be below "
                       "transport.liveness / 4. Written in s."));
  k.push_back(integer("transport", "retries", "2", "[0, 10]",
                      "Retries of a request whose reply timed out (safe: replies are cached)."));
  k.push_back(integer("transport", "max_message_size", "256", "[1, 4096]",
                      "Largest message accepted, in MiB.", "MiB"));
  k.push_back(quantity("transport", "startup_timeout", kTime, "s", "20 s", "> 0",
                       "Time a started service has to answer the handshake; written in s."));
  return k;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace
}  // namespace internal

bool Range::contains(double v) const {
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Range::describe(double unit_factor, std::string_view unit) const {
  const auto show = [&](double si) {
    std::string s = format_short(si / unit_factor);
    if (!unit.empty()) s += " " + std::string(unit);
    return s;
  };
  if (lo && hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + show(*lo) + ", " + show(*hi) +
           (hi_open ? ")" : "]");
  }
  if (lo) return (lo_open ? "> " : ">= ") + show(*lo);
  if (hi) return (hi_open ? "< " : "<= ") + show(*hi);
  return "any value";
}

std::string KeySpec::kind_name() const {
  switch (kind) {
    case KeyKind::kQuantity:
      return dimension_name(dim) + " (" + unit + ")";
    case KeyKind::kPercent:
      return "percent";
    case KeyKind::kNumber:
      return "number";
    case KeyKind::kInteger:
      return unit_note.empty() ? "integer" : "integer (" + unit_note + ")";
    case KeyKind::kEnum: {
      std::string s = "one of";
      for (std::size_t i = 0; i < allowed.size(); ++i) s += (i ? ", " : " ") + allowed[i];
      return s;
    }
    case KeyKind::kBool:
      return "true or false";
    case KeyKind::kString:
      return "string";
    case KeyKind::kPercentList:
      return "list of percents";
    case KeyKind::kIntegerList:
      return list_length ? "list of " + std::to_string(list_length) + " integers"
                         : "list of integers";
  }
  return "?";
}

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = internal::build_schema();
  return schema;
}

const KeySpec* find_key_spec(std::string_view full) {
  for (const auto& k : case_schema()) {
    if (full.size() == k.section.size() + 1 + k.name.size() && full.starts_with(k.section) &&
        full[k.section.size()] == '.' && full.substr(k.section.size() + 1) == k.name) {
      return &k;
    }
  }
  return nullptr;
}

const std::vector<std::string>& schema_sections() {
  static const std::vector<std::string> sections = [] {
    std::vector<std::string> s;
    for (const auto& k : case_schema()) {
      if (std::find(s.begin(), s.end(), k.section) == s.end()) s.push_back(k.section);
    }
    return s;
  }();
  return sections;
}

std::string schema_help() {
  std::ostringstream out;
  out << "Case file keys (TOML). Quantities are strings with a unit, e.g. \"65 MN/mm\"; known "
         "units: "
      << known_units() << ".\n";
  std::string section;
  for (const auto& k : case_schema()) {
    if (k.section != section) {
      section = k.section;
      out << "\n[" << section << "]\n";
    }
    out << "  " << k.full_name() << "  (" << k.kind_name() << ")\n";
    out << "      default: ";
    switch (k.default_kind) {
      case DefaultKind::kValue:
        out << k.default_text;
        break;
      case DefaultKind::kRequired:
        out << "none, required";
        break;
      case DefaultKind::kUnset:
        out << "unset (e.g. " << k.example << ")";
        break;
      case DefaultKind::kFileStem:
        out << "the case file's stem";
        break;
    }
    if (k.range.bounded()) {
      out << "; allowed: " << k.range.describe(k.unit_factor, k.unit);
      if (k.kind == KeyKind::kPercentList || k.kind == KeyKind::kIntegerList) out << " each";
    }
    out << "\n      " << k.help << "\n";
  }
  return out.str();
}

std::string closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = internal::edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Close means a typo, not a different word: at most a third of the letters changed.
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  return best_d <= limit ? best : std::string();
}

std::string format_double(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, ptr) : std::string("nan");
}

std::string format_short(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

}  // namespace mushy
