#pragma once
// The deal.II capsule FEM behind the FEM contract (backend "dealii"): translates FemSetup into
// capsule::Parameters, runs one CapsuleSolver::advance_to per increment and reports the cavity
// wall as the interface.
//
// Interface convention (same as the kinematic backend): plane strain, a closed counter-clockwise
// polygon of the magnet cavity over the whole width, metres, x = 0 on the symmetry plane, the lower
// die through y = 0 where it first touches the capsule; `reduction` is the CAPSULE's height
// reduction (die stroke / initial capsule height), which is what stroke.final_reduction
// prescribes here. The node count never changes (the mesh is not rebuilt). Axisymmetric runs
// report the meridian profile (r, z) as modelled, from the axis at the bottom to the axis at the
// top (InterfaceState.meridian, no mirroring); magnet_volume is then the volume of revolution.
//
// Two-way coupling: FemAdvance.prescribed_pressure replaces the cavity's volume constraint by a
// uniform pressure; FemAdvance.segment_pressure by one pressure per segment of the interface the
// last reply reported (CapsuleSolver::advance_with_segment_pressures). They exclude each other.
#include <memory>
#include <optional>

#include "fem_service/backends/dealii/parameters.h"
#include "fem_service/fem_backend.h"

namespace mushy::fem {

namespace capsule {
class CapsuleSolver;
struct IncrementReport;
}  // namespace capsule

class DealiiBackend final : public FemBackend {
 public:
  // single_thread (default on) caps deal.II at one worker thread for the process: the
  // increments then repeat bit for bit on any machine, which resuming a run by re-advancing the
  // FEM relies on (with 2 threads instead of 1 the interface moves by ~1e-15 relative and the die
  // load by ~5e-10; the solver's own loops are serial, so one thread costs nothing).
  explicit DealiiBackend(bool single_thread = true);
  ~DealiiBackend() override;
  std::string name() const override { return "dealii"; }
  std::vector<std::string> capabilities() const override {
    return {"plane-strain", "axisymmetric",     "save-restore", "prescribed-pressure",
            "friction",     "segment-pressure", "inclined-dies"};
  }
  v1::InterfaceState setup(const v1::FemSetup& setup) override;
  // From the solver's parameters (params_); the stroke's length and increments from setup_.
  ParamList parameters() const override;
  v1::InterfaceState advance(const v1::FemAdvance& request, wire::Progress& progress) override;
  std::unique_ptr<State> save() const override;
  void restore(const State& state) override;

  // FemSetup -> solver parameters, with every check that needs the whole setup (exposed for
  // tests): the capsule's outer size from zeta or the explicit keys.
  static capsule::Parameters parameters_from(const v1::FemSetup& setup);
  const capsule::CapsuleSolver& solver() const { return *solver_; }
  // The last increment's solver report (powers, iterations, timings).
  const capsule::IncrementReport& last_report() const { return *last_; }

 private:
  struct Saved;
  v1::InterfaceState state(std::uint32_t increment, bool with_mesh) const;
  void fill_mesh(v1::FemMesh& mesh) const;
  v1::FemSetup setup_;
  capsule::Parameters params_;  // what the solver was built with
  std::unique_ptr<capsule::CapsuleSolver> solver_;
  std::unique_ptr<capsule::IncrementReport> last_;
  std::uint32_t increment_ = 0;
};

// Uniform wall thickness t such that the capsule's volume rate Vc / (V + Vc) is zeta [3.5], for
// a w x h magnet (plane strain: rectangle; axisymmetric: cylinder of diameter w).
double wall_thickness_for(double zeta, double w, double h, bool axisymmetric);

}  // namespace mushy::fem
