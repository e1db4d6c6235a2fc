#pragma once
// The 3D distinct element engine [4.1–4.25] for grains of one shape kernel (sphere_kernel.h,
// spheroid_kernel.h): m v̇ + F_c + F_ℓ = m g, I ω̇ + ω × Iω + M_c = 0.
//
//   set_dies(lo, hi), set_profile(nodes)   the walls: flat dies, revolved FEM interface
//   pack_cylinder(R, H)                    initial disposition (spec section 5), relaxed
//   place(grains)                          or grains placed by hand (tests, tools)
//   advance_dies / advance_profile / advance   walls move linearly to targets over a duration
//   run(n)                                 n steps with the walls fixed
//   measure()                              alignment, energies, overlaps, solid fraction
//   save() / restore()                     the whole state (implicit coupling's redo)
//   write_state() / read_state(), save_file() / restore_file()
//                                          the same as a checkpoint file (state_file.h): a
//                                          fresh engine of the same parameters continues the
//                                          run bit for bit
//
// Each step: walls move → neighbour lists (rebuilt on displacement) → contact geometry (the
// kernel) → contact law (chosen once, std::visit per call, not per pair) → drag → symplectic
// Euler for translation and the splitting of rigid_body.h for rotation.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dem_service/common/increment_stats.h"
#include "dem_service/common/measures.h"
#include "dem_service/common/numerical_error.h"
#include "dem_service/common/packing_result.h"
#include "dem_service/common/thread_pool.h"
#include "dem_service/common/timings.h"
#include "dem_service/contact/law_registry.h"
#include "dem_service/engine3d/engine3d_params.h"
#include "dem_service/engine3d/sphere_kernel.h"
#include "dem_service/engine3d/spheroid_kernel.h"
#include "dem_service/engine3d/step_loads3d.h"
#include "dem_service/liquid/stokes_drag.h"
#include "dem_service/neighbours/neighbour_list3d.h"
#include "dem_service/particles/particles3d.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/revolved_profile.h"

namespace mushy::dem3d {

using dem::NumericalError;
using dem::ProgressFn;
using dem::Timings;

// A load from outside the engine (e.g. the liquid cells of billet3d.h), called once per step
// after the contact, drag and body forces with the step's time and dt: it adds to the grains'
// force and torque fields (add_force / add_torque) and returns the power it dissipates (W).
// Also called during packing if set before it. Not part of save() / restore().
using ExternalLoadFn = std::function<double(Particles3D& grains, double time, double dt)>;

// The packing's report (common/packing_result.h) and what only the 3D packing has.
struct PackingResult3D : dem::PackingResult {
  double lattice_spacing = 0.0;      // kHcpQuench: d of the lattice (m)
  double initial_max_overlap = 0.0;  // before relaxation, fraction of b
  GeometryCounters3D geometry;       // of the relaxation
};

// The common statistics (common/increment_stats.h) with the wall force split: the upper die's
// share, and the revolved profile's (its segments and ring edges; Σ segment_force = it). Divide
// segment_force by RevolvedProfile::segment_area for a pressure (Engine3D::segment_pressure).
struct IncrementStats3D : dem::IncrementStats {
  double mean_die_force = 0.0;      // N, time average of the normal force on the upper die
  double mean_profile_force = 0.0;  // N
};

// The common measures (common/measures.h) and what the 3D scenes add.
struct Measures3D : dem::Measures {
  double potential_energy = 0.0;     // −Σ m g·x
  double dissipated = 0.0;           // J, since place() / pack()
  double cavity_volume = 0.0;        // NaN when no wall encloses the grains
  double die_force[2] = {0.0, 0.0};  // N, elastic normal force on the lower and upper die
  GeometryCounters3D geometry;       // every step since place() / pack (packing excluded)
};

// The parameters a run's continuation depends on, by their case-file keys, with the shape
// kernel's name: a checkpoint is refused by an engine whose values differ (the packing's
// parameters and the seed are not here, a restored engine does not pack).
std::vector<std::pair<std::string, std::string>> state_parameters_3d(const Engine3DParams& p,
                                                                     std::string_view kernel);

template <class Kernel>
class Engine3D {
 public:
  struct State {
    Particles3D particles;
    NeighbourList3D neighbours;
    DiePlanes3D dies;
    RevolvedProfile profile;
    double time = 0.0;
    std::uint64_t steps = 0;
    double dissipated = 0.0;
  };

  explicit Engine3D(const Engine3DParams& params);

  void set_dies(double lower, double upper);
  void set_profile(std::vector<Vec2> nodes);
  void clear_walls();

  // Fills the cylinder ρ ≤ R, 0 ≤ z ≤ H (walls: dies at 0 and H, the side as a profile) with
  // params.count grains at params.solid_fraction and relaxes them with the walls fixed.
  PackingResult3D pack_cylinder(double radius, double height, const ProgressFn& progress = {});
  // Grains given (shape and kinematics); masses, inertias and the time step derived here.
  void place(const Particles3D& grains);

  IncrementStats3D advance_dies(double lower, double upper, double duration);
  IncrementStats3D advance_profile(const std::vector<Vec2>& target, double duration);
  IncrementStats3D advance(std::optional<std::pair<double, double>> dies,
                           const std::vector<Vec2>* profile, double duration);
  IncrementStats3D run(std::uint64_t n);
  Measures3D measure() const;

  State save() const;
  void restore(const State& s);

  // The checkpoint: section "engine3d" of a state file (state_file.h). Everything run() and
  // advance() continue from: the parameters' check list (state_parameters_3d), the grains
  // (every field, masses and inertias included), the dies and the profile with their motion
  // state and rebuild marks, the neighbour lists with their contact histories (tangential
  // springs, warm starts), the clock, the step count, the dissipated energy, the geometry
  // counters, the time step. Taken between increments (the walls' motion is written, but an
  // advance() cut in the middle cannot be resumed by the caller). The external load is not
  // part of it: its owner writes its own section to the same writer (e.g. the liquid cells).
  // write_state() throws std::invalid_argument before any grain is placed.
  void write_state(dem::StateWriter& w) const;
  // Throws std::invalid_argument naming the file, the section and the problem: no such
  // section, a parameter that differs (named, with both values), a truncated or inconsistent
  // field. The engine is unchanged when it throws. The external load is kept as set.
  void read_state(const dem::StateFile& file);
  void save_file(const std::string& path) const;  // write_state, written atomically
  void restore_file(const std::string& path);     // read_state of StateFile::read(path)

  // Pa: stats.segment_force over the current profile's frustum areas (0 for a segment of no
  // area); empty when the sizes do not match (no profile, or stats of another profile).
  std::vector<double> segment_pressure(const IncrementStats3D& stats) const;

  const Particles3D& particles() const { return particles_; }
  Particles3D& particles() { return particles_; }
  const DiePlanes3D& dies() const { return dies_; }
  const RevolvedProfile& profile() const { return profile_; }
  const NeighbourList3D& neighbours() const { return neighbours_; }
  const Engine3DParams& params() const { return params_; }
  const Kernel& kernel() const { return kernel_; }
  double time() const { return time_; }
  std::uint64_t step_count() const { return steps_; }
  double time_step() const { return dt_; }
  double critical_time_step() const { return dt_critical_; }
  double total_energy() const;  // kinetic + elastic + potential, J
  double dissipated() const { return dissipated_; }
  std::size_t memory_bytes() const;  // heap bytes of the particle state and neighbour lists
  unsigned threads() const { return pool_->size(); }
  // Rebuild the neighbour lists now (normally done on displacement).
  void rebuild_neighbours();
  // The external load (an empty function removes it); its time counts as Timings::liquid.
  void set_external_load(ExternalLoadFn fn) { external_load_ = std::move(fn); }

 private:
  struct StepTotals;
  template <class Model>
  void forces(const Model& model, double dt, StepTotals& t, bool check_overlap);
  template <class Model>
  PairLoad3D pair_load(const Model& model, double dt, PairEntry3D& e,
                       GeometryCounters3D& geometry) const;
  template <class Model>
  WallLoad3D wall_load(const Model& model, double dt, WallEntry3D& w) const;
  // A listed contact's load into its grains and the step's totals, called in list order (an
  // overlap past time.max_overlap throws).
  void add_pair_load(const PairEntry3D& e, const PairLoad3D& l, StepTotals& t, bool check_overlap);
  void add_wall_load(const WallEntry3D& w, const WallLoad3D& l, StepTotals& t, bool check_overlap);
  void liquid_and_body_forces(StepTotals& t);
  void integrate(double dt, StepTotals& t);
  template <class Model>
  void step(const Model& model, double dt, StepTotals& t, bool check_overlap);
  IncrementStats3D run_steps(std::uint64_t n, double dt, bool moving);
  std::uint64_t relax_quench(std::uint64_t max_steps, double& residual);
  std::uint64_t relax_fire(double scale, double tolerance, std::uint64_t max_steps,
                           double& residual);
  // pack_cylinder()'s steps.
  std::uint64_t relax_packing(bool grow, double scale0, const ProgressFn& progress,
                              double& residual);
  void end_packing(double radius, double height, std::uint64_t steps);
  double residual_force() const;
  double elastic_energy() const;
  Contact3D pair_geometry(const PairEntry3D& e) const;
  Contact3D wall_geometry(const WallEntry3D& w) const;
  Vec3 wall_velocity(const WallEntry3D& w, const Contact3D& c) const;
  void set_masses();
  void choose_time_step();
  void check_finite(const char* where) const;
  void overlap_error(std::size_t i, std::size_t j, double ratio, const char* what) const;
  const RevolvedProfile* profile_ptr() const { return profile_.empty() ? nullptr : &profile_; }

  Engine3DParams params_;
  Kernel kernel_;
  GeometryCounters3D geometry_;  // since place()
  dem::ContactModelVariant<3> model_;
  dem::PackingModel<3> packing_model_;
  StokesDrag drag_;
  // The step's loops on run.threads threads; their per-entry results, added in list order.
  std::unique_ptr<dem::ThreadPool> pool_;
  std::vector<PairLoad3D> pair_loads_;
  std::vector<WallLoad3D> wall_loads_;
  std::vector<BodyLoad3D> body_loads_;
  std::vector<GeometryCounters3D> thread_geometry_;
  Particles3D particles_;
  NeighbourList3D neighbours_;
  DiePlanes3D dies_;
  RevolvedProfile profile_;
  GrainField full_a_, full_b_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double dissipated_ = 0.0;
  double dt_ = 0.0, dt_critical_ = 0.0;
  double r_min_ = 0.0;  // smallest minor semi-axis
  ExternalLoadFn external_load_;
};

extern template class Engine3D<SphereKernel>;
using SphereEngine = Engine3D<SphereKernel>;
extern template class Engine3D<SpheroidKernel>;  // spheroid_engine3d.cc
using SpheroidEngine = Engine3D<SpheroidKernel>;

}  // namespace mushy::dem3d
