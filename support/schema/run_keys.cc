// The keys of the run as a whole and of the scene it sets up: [run], [geometry], [stroke].
#include "mushy/v1/mushy.pb.h"
#include "support/schema/key_builders.h"
#include "support/schema/section_keys.h"

namespace mushy::schema {

using namespace dims;

// [run]: what is run, how it is named and where its results go.
void declare_run_keys(std::vector<KeySpec>& k) {
  {
    KeySpec name = string("run", "name", "",
                          "Name of the run; its results go to <output_dir>/<name>/. "
                          "Default: the case file's name without its extension.",
                          check_run_name);
    name.default_kind = DefaultKind::kFileStem;
    name.default_text.clear();
    name.example = "\"upsetting-80\"";
    k.push_back(std::move(name).for_orchestrator());
  }
  k.push_back(integer("run", "seed", "1", ">= 0",
                      "Seed of the random grain packing; the same seed gives the same grains.")
                  .to_dem("seed"));
  k.push_back(
      integer("run", "threads", "0", "[0, 256]",
              "Threads of the DEM's step loops (contact geometry and laws, drag, integration; "
              "the liquid cells and the neighbour lists stay on one). 0: in plane strain every "
              "core the run may use (mushy sweep and mushy study share the cores between the "
              "runs they start at once), in 3D one (two measured slower on the chapter-4 case). "
              "The results do not depend on it: the same seed gives the same result on any "
              "number.")
          .to_dem("threads"));
  k.push_back(
      enumeration(
          "run", "mode",
          {"one-way", "two-way-explicit", "two-way-implicit", "none", "fem-only", "replay"},
          "Coupling mode. one-way: the FEM drives and the DEM follows the recorded interface (the "
          "thesis's method). two-way-explicit: per increment the FEM advances under the pressure "
          "the DEM last returned, then the DEM follows (needs liquid.cavity_bulk_modulus). "
          "two-way-implicit: each increment iterated until pressure and interface agree "
          "(coupling.* keys). none: no capsule, a billet of geometry.magnet_width x magnet_height "
          "upset directly between flat dies at stroke.die_speed; only the DEM runs (thesis ch. 5). "
          "fem-only: the capsule FEM alone (no grains), e.g. to design a capsule. replay: the DEM "
          "follows the interfaces recorded in run.replay_from (no FEM is started).")
          .to_dem_by_hook("scene"));
  k.push_back(
      enumeration("run", "fidelity", {"case", "fast", "default", "accurate"},
                  "Sets the approximation knobs together (docs/accuracy.md gives each preset's "
                  "measured error and cost). case: as the case file and the defaults say; fast, "
                  "default, accurate: the preset's values replace the file's for the knobs it "
                  "sets (mushy validate shows them), and --set still changes any one of them.")
          .for_orchestrator());
  k.push_back(boolean("run", "pipeline", true,
                      "one-way: solve FEM increment k+1 while the DEM follows increment k (both "
                      "processes busy on two cores); the DEM's results are those of false.")
                  .for_orchestrator());
  k.push_back(optional_string("run", "replay_from", "results/plane_strain_capsule/results.h5",
                              "run.mode = replay: the results.h5 of an earlier one-way run whose "
                              "interfaces the DEM follows (same stroke.increments).",
                              check_not_empty)
                  .for_orchestrator());
  k.push_back(
      string("run", "output_dir", "results",
             "Folder in which the run's folder is made (relative to the working directory); made "
             "if missing, it must be writable.",
             check_output_dir)
          .for_orchestrator());
}

// [geometry]: the dimension and size of the magnet.
void declare_geometry_keys(std::vector<KeySpec>& k) {
  k.push_back(
      enumeration("geometry", "dimension", v1::Dimension_descriptor(),
                  "Dimension of the scene. plane-strain: a 2D slice of given thickness; "
                  "axisymmetric: a cylindrical capsule and magnet (magnet_width is the diameter), "
                  "its grains 3D spheroids or spheres in the revolved interface.")
          .to_fem("geometry.dimension")
          .to_dem("dimension"));
  k.push_back(quantity("geometry", "magnet_width", kLength, "mm", "10 mm", "> 0",
                       "Initial width w of the magnet (the capsule's cavity), written in mm. "
                       "Unstated in the thesis (models.md section 9); h/w = 1 there.")
                  .to_fem("geometry.magnet_width"));
  k.push_back(quantity("geometry", "magnet_height", kLength, "mm", "10 mm", "> 0",
                       "Initial height h of the magnet, written in mm.")
                  .to_fem("geometry.magnet_height"));
  k.push_back(optional_number(
                  "geometry", "magnet_aspect_ratio", "2", "[0.05, 20]",
                  "Magnet aspect ratio xi = h/w [3.4]. Set: the magnet is resized to height/width "
                  "= xi at the size magnet_width and magnet_height state, plane strain at their "
                  "area w h, axisymmetric at their volume pi w^2 h / 4 (w the diameter); every "
                  "consumer (FEM, DEM packing, billet, crop, summary) sees the resized width and "
                  "height. Unset: the stated width and height as they are. Thesis ch. 3: 0.33 to "
                  "3.0 at constant magnet size.")
                  .to_fem_by_hook("geometry.magnet_width")
                  .to_fem_by_hook("geometry.magnet_height"));
  k.push_back(
      quantity("geometry", "thickness", kLength, "mm", "1 mm", "> 0",
               "Out-of-plane thickness of the plane-strain slice, written in mm. The mass, drag, "
               "contact springs and liquid forces scale with it; the kinematics, A "
               "and the pressures do not.")
          .to_fem("geometry.thickness")
          .to_dem("grains.thickness"));
}

// [stroke]: how far and how fast the die moves, in how many increments.
void declare_stroke_keys(std::vector<KeySpec>& k) {
  k.push_back(percent("stroke", "final_reduction", "50 %", "(0, 90]",
                      "Final height reduction dh/h of the workpiece, written in %: the die "
                      "stroke over the initial height of what the dies upset, the capsule with "
                      "fem.backend = dealii, the magnet itself with kinematic (no wall) and in a "
                      "billet. The magnet's own reduction is reported beside it "
                      "(/metrics/magnet_reduction). Thesis: 50 % (ch. 2), 35 % (ch. 3).")
                  .to_fem("stroke.final_reduction"));
  k.push_back(quantity("stroke", "die_speed", kSpeed, "mm/s", "1 mm/s", "> 0",
                       "Speed of the upper die (the lower die is fixed), written in mm/s. "
                       "Unstated in the thesis; the flow stress's strain-rate term needs it.")
                  .to_fem("stroke.die_speed"));
  k.push_back(integer("stroke", "increments", "50", "[1, 100000]",
                      "FEM increments over the stroke; the DEM follows the interface between them.")
                  .to_fem("stroke.increments"));
}

}  // namespace mushy::schema
