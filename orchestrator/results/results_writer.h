// The HDF5 results file of one run, written as the run goes. Layout: docs/results_layout.md.
//
// Legal call order:
//
//   ResultsWriter(h5, info)          creates/truncates the file; status "running"
//   write_setup(fem, dem)            exactly once: increment 0 (interface, packed state,
//                                    frame_0000)
//     or instead of both: ResultsWriter::reopen(h5, k)   a file of an interrupted run, cut back
//                                    to increment k; continues as after append_increment(k)
//   repeat, increments strictly increasing:
//     append_increment(iface, report, times[, coupling])
//     [write_frame(frame, iface, reduction)]   any time after write_setup, increments increasing
//   set_status("completed" | "failed: <message>")   any time; the last call wins
//   ~ResultsWriter()                  closes; if destroyed by an exception unwinding while the
//                                     status is still "running", the status becomes "failed: ..."
//
// FEM meshes: any call whose InterfaceState carries a non-empty mesh (write_setup's FEM reply,
// append_increment, write_frame) stores it as /fem/mesh_NNNN (NNNN = its increment), once per
// increment: a later mesh for an increment already stored is ignored. A malformed mesh makes the
// call throw std::invalid_argument before anything is written.
//
// Every call flushes the file (H5Fflush) before returning, so a crash loses at most the call in
// progress. The file is exclusively locked by HDF5 while open: read it (write_xdmf, write_plots,
// write_summary, h5dump) after the writer is destroyed, or with HDF5_USE_FILE_LOCKING=FALSE.
// Not thread-safe (the HDF5 build is serial): call a writer from one thread at a time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "mushy/v1/mushy.pb.h"
#include "orchestrator/results/coupling_record.h"
#include "orchestrator/results/resume_point.h"
#include "orchestrator/results/run_info.h"

namespace mushy::results {

class ResultsWriter {
 public:
  // Creates (truncating) the file and stores /case, /case_resolved, /overrides and the root
  // attributes. Throws std::runtime_error if the file cannot be created.
  ResultsWriter(const std::filesystem::path& h5, const RunInfo& info);
  ~ResultsWriter();
  ResultsWriter(ResultsWriter&&) noexcept;
  ResultsWriter& operator=(ResultsWriter&&) noexcept;
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // The undeformed interface (FEM) and the packed state (DEM): row 0 of /interface/coords and
  // /metrics, /setup/packing, and the packed grains as frame_0000 when dem.frame() has grains.
  // The FEM reply may be empty (mode "none": no capsule); then /interface is not written.
  // Stores the root attribute die_angle and, when the FEM reply has one, the mesh at increment 0.
  void write_setup(const mushy::v1::SetupReply& fem, const mushy::v1::SetupReply& dem);

  // One coupled increment: a row of every /metrics series, of /interface/coords, of
  // /distribution (with /distribution/solid_fraction once a Distribution carries one per cell)
  // and /crop. iface.increment and report.increment must agree and exceed the
  // previous increment; the interface keeps its node count and segments. Without an interface
  // at setup (mode "none") iface carries no coords, only increment, time, reduction and the die
  // positions. report.liquid, when set, fills the liquid_* series (NaN otherwise).
  // coupling (two-way runs): fills the coupling_* series (NaN without) and a row of /coupling;
  // its pressure keeps the width of the run's first record. A record that cannot be stored
  // (CouplingSeries::check: no iterate, a history not one per iterate, no pressure, another
  // width) throws std::invalid_argument before anything is written.
  void append_increment(const mushy::v1::InterfaceState& iface, const mushy::v1::DemReport& report,
                        const IncrementTimes& t, const CouplingRecord* coupling = nullptr);

  // A grain-state snapshot /frames/frame_NNNN at iface.increment (strictly after the previous
  // frame's increment), with the interface polygon (possibly empty) and the die positions at that
  // moment, and frame.liquid's cells under /frames/frame_NNNN/liquid when it has any.
  // frame.dimension 2 (or 0): plane strain (position/velocity/force 2 per grain, angle, omega 1).
  // frame.dimension 3 (axisymmetric): position, velocity, omega, force 3 per grain, no angle, the
  // orientation as quaternion (4 per grain) and/or axis (3 per grain; the missing one is derived),
  // liquid cells as tetrahedra (vertices_per_cell 4). A field of the wrong size, a 3D field in a
  // 2D frame (or angle in a 3D one), or cells that do not fit the dimension throw
  // std::invalid_argument naming the field, the count found and the count expected, before
  // anything is written. write_setup checks its packed frame the same way, before it writes.
  void write_frame(const mushy::v1::Frame& frame, const mushy::v1::InterfaceState& iface,
                   double reduction);

  // Root attribute "status": "running", "completed" or "failed: <message>".
  void set_status(const std::string& status);

  // Reopens an existing results file to continue a run after `keep_through` (<= the completed
  // increment of read_resume_point): every row/frame/mesh/coupling row of a later increment is
  // removed (datasets shrunk, groups of later frames and meshes unlinked), the status set back
  // to "running", and the writer continues as if append_increment had just been called for
  // keep_through (write_setup is not called again). Continued with the same calls, the file ends
  // with the content of a run never interrupted (timings and timestamps aside). Throws
  // std::runtime_error naming the file and the reason if it is not a mushy results file (with a
  // setup) or keep_through > completed.
  static ResultsWriter reopen(const std::filesystem::path& h5, std::uint32_t keep_through);

 private:
  ResultsWriter();

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mushy::results
