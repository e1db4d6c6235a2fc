#pragma once
// The 2D distinct element engine [2.1]: m v̇ + F_c + F_ℓ = 0, I ω̇ + M_c = 0.
//
//   pack(cavity)          random disposition in the undeformed cavity, relaxed until stable
//   advance(target, T)    steps while the interface moves linearly to `target` over T seconds
//   measure()             alignment, its distribution, crop loss, energies
//   save() / restore()    the whole state, for implicit coupling's redo of an increment
//   write_state() / read_state(), save_file() / restore_file()
//                         the same as a checkpoint file (state_file.h): a fresh Engine with the
//                         same params, restored from it, continues bit-identically
//
// Each step: neighbour lists (rebuilt on displacement) → contact geometry (shape kernel) →
// contact law → liquid drag → symplectic Euler. The shape and the contact law are fixed per
// run and compiled into the loop (std::visit once per call, not per pair).
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem_service/common/increment_stats.h"
#include "dem_service/common/measures.h"
#include "dem_service/common/numerical_error.h"
#include "dem_service/common/packing_result.h"
#include "dem_service/common/thread_pool.h"
#include "dem_service/common/timings.h"
#include "dem_service/contact/law_registry.h"
#include "dem_service/engine2d/engine_params.h"
#include "dem_service/engine2d/step_loads.h"
#include "dem_service/liquid/cells/cell_liquid_velocity.h"
#include "dem_service/liquid/cells/liquid_cells_2d.h"
#include "dem_service/liquid/oseen_drag.h"
#include "dem_service/metrics/alignment.h"
#include "dem_service/metrics/crop.h"
#include "dem_service/neighbours/neighbour_list2d.h"
#include "dem_service/particles/particles.h"
#include "dem_service/state/state_file.h"
#include "dem_service/walls/die_planes.h"
#include "dem_service/walls/wall_polygon.h"

namespace mushy::dem {

// The common measures (common/measures.h) and the plane-strain ones.
struct Measures2D : Measures {
  double alignment_cropped = 0.0;  // A inside the crop of [3.1]
  double crop_loss = 0.0;
  Rectangle crop;
  Grid grid;
  double interface_force = 0.0;  // N, at this instant
  double cavity_area = 0.0;      // capsule: the interface's area; billet: the liquid cells' union
  double perimeter = 0.0;        // length of the walls the grains press on (billet: both dies)
};

class Engine {
 public:
  struct State {
    Particles particles;
    NeighbourList neighbours;
    WallPolygon wall;
    DiePlanes dies;
    double time = 0.0;
    // The liquid cells (liquid.model = cells / cells-volume) as the bytes of a state file's
    // section: CGAL's triangulation must keep its storage order to continue bit for bit.
    std::shared_ptr<const std::string> cells;
  };

  explicit Engine(const EngineParams& params);

  PackingResult pack(const std::vector<Vec2>& cavity, const ProgressFn& progress = {});
  IncrementStats advance(const std::vector<Vec2>& target, double duration,
                         const ProgressFn& progress = {});
  // Billet scenes: the dies move linearly to (lower, upper) over `duration` seconds.
  IncrementStats advance_dies(double lower, double upper, double duration,
                              const ProgressFn& progress = {});
  Measures2D measure() const;

  // With liquid cells, their whole state too (the kept triangulation, the pressure history).
  State save() const;
  void restore(const State& s);

  // The checkpoint: section "engine" of a state file. Everything advance() continues from
  // (grains, neighbour lists with their contact history, walls, clock, time step, critical step,
  // minor semi-axis, whether the polygon is a wall), and with liquid cells the section
  // "liquid_cells" (LiquidCells2D::write_state). read_state() checks that the file was written with
  // the same physical parameters and sizes, and leaves the engine unchanged when it throws.
  void write_state(StateWriter& w) const;
  void read_state(const StateFile& file);
  // A file holding only the engine's section, written atomically.
  void save_file(const std::string& path) const;
  void restore_file(const std::string& path);

  // Pa per interface segment: stats.segment_force over each segment's length (now) × the
  // thickness. Empty without a polygon.
  std::vector<double> segment_pressure(const IncrementStats& stats) const;

  // For tests and tools: place grains directly (shape fields and kinematics), then call
  // set_walls(); the masses and the time step are derived as in pack().
  void place(const Particles& grains, const std::vector<Vec2>& cavity);
  // Run n steps with the walls fixed (tests, benchmarks).
  IncrementStats run(std::uint64_t n);

  const Particles& particles() const { return particles_; }
  Particles& particles() { return particles_; }
  const WallPolygon& wall() const { return wall_; }
  const DiePlanes& dies() const { return dies_; }
  bool has_polygon() const { return polygon_active_; }
  // The liquid cells, when the liquid model has them (else null).
  const liquid::LiquidCells2D* liquid_cells() const { return cells_.get(); }
  // liquid.flow = cells: the liquid's velocity at each grain at the last step; else empty.
  const std::vector<Vec2>& cell_liquid_velocity() const { return cell_flow_.velocity(); }
  const EngineParams& params() const { return params_; }
  double time() const { return time_; }
  double time_step() const { return dt_; }
  double critical_time_step() const { return dt_critical_; }
  double minor_semi_axis() const { return r_; }
  std::uint64_t neighbour_builds() const { return neighbours_.builds(); }
  double total_energy() const;  // kinetic + elastic, J
  unsigned threads() const { return pool_->size(); }

 private:
  struct StepTotals;
  template <class Shape, class Model>
  void forces(const Model& model, double dt, StepTotals& totals, bool check_overlap);
  // A listed contact's load into its grains (and the step's totals; an overlap past
  // time.max_overlap throws), called in list order.
  void add_pair_load(const PairEntry& e, const PairLoad& l, StepTotals& totals, bool check_overlap);
  void add_wall_load(const WallEntry& w, const WallLoad& l, StepTotals& totals, bool check_overlap);
  template <class Shape, class Model>
  PairLoad pair_load(const Model& model, double dt, PairEntry& e, GeometryCounters& geometry) const;
  template <class Shape, class Model>
  WallLoad wall_load(const Model& model, double dt, WallEntry& w) const;
  template <class Shape>
  void drag(StepTotals& totals);
  void liquid_cells(double dt, StepTotals& totals);
  IncrementStats run_motion(double span, const ProgressFn& progress);
  void rebuild_neighbours();
  template <class Shape, class Model>
  void step(const Model& model, double dt, StepTotals& totals, bool check_overlap);
  template <class Shape>
  std::uint64_t relax_fire(double scale, double tolerance, std::uint64_t max_steps,
                           double& residual);
  template <class Shape>
  std::uint64_t relax_quench(double tolerance, std::uint64_t max_steps, double& residual);
  template <class Fn>
  void with_kernels(Fn&& fn);
  // pack()'s steps.
  Particles random_disposition(double scale0);
  std::uint64_t relax_packing(double scale0, const ProgressFn& progress, double& residual);
  void end_packing();
  // Throws NumericalError when a packed grain's centre is outside the cavity (wall_).
  void check_packed_inside() const;
  liquid::LiquidParameters liquid_parameters() const;

  void set_masses();
  void choose_time_step();
  double residual_force() const;
  double elastic_energy() const;
  // The geometry of one listed contact now (outside the hot loop: runtime shape switch).
  Contact2D pair_geometry(const PairEntry& e) const;
  Contact2D wall_geometry(const WallEntry& w) const;
  void check_finite(const char* where) const;
  void write_cells(StateWriter& w) const;  // section "liquid_cells"
  // Section "liquid_cells" read into new cells (the engine is not touched).
  std::unique_ptr<liquid::LiquidCells2D> read_cells(const StateFile& file) const;
  bool uses_cells() const;  // liquid.model = cells / cells-volume

  EngineParams params_;
  ContactModelVariant<2> model_;
  PackingModel<2> packing_model_;
  PairMethod method_;  // of the pair geometry now (packing uses the robust one)
  OseenDrag drag_;
  // The step's loops on run.threads threads; their per-entry results, summed in list order.
  std::unique_ptr<ThreadPool> pool_;
  std::vector<PairLoad> pair_loads_;
  std::vector<WallLoad> wall_loads_;
  std::vector<DragLoad> drag_loads_;
  std::vector<GeometryCounters> thread_geometry_;
  std::vector<std::uint64_t> thread_drag_hits_;
  Particles particles_;
  NeighbourList neighbours_;
  WallPolygon wall_;
  DiePlanes dies_;
  bool polygon_active_ = true;  // the interface polygon is a wall (always but in billet strokes)
  std::unique_ptr<liquid::LiquidCells2D> cells_;
  std::vector<Vec2> centres_, velocities_;         // buffers for the liquid cells
  liquid::CellLiquidVelocity<Vec2, 3> cell_flow_;  // liquid.flow = cells: the cells' liquid
  std::vector<double> full_a_, full_b_;
  std::vector<double> segment_force_;  // Σ over the increment's steps, sized once per increment
  double time_ = 0.0;
  double dt_ = 0.0, dt_critical_ = 0.0;
  // The drag is stiff enough to set the critical step (choose_time_step); then the packing
  // relaxes without it (packing_ while it runs).
  bool stiff_drag_ = false, packing_ = false;
  double r_ = 0.0;  // minor semi-axis of the grains
};

}  // namespace mushy::dem
