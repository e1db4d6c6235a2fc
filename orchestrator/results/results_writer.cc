#include "orchestrator/results/results_writer.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <exception>
#include <optional>
#include <stdexcept>
#include <vector>

#include "orchestrator/results/impl/coupling_series.h"
#include "orchestrator/results/impl/crop_series.h"
#include "orchestrator/results/impl/distribution_series.h"
#include "orchestrator/results/impl/fem_mesh.h"
#include "orchestrator/results/impl/frame_series.h"
#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/interface_series.h"
#include "orchestrator/results/impl/metric_series.h"
#include "orchestrator/results/impl/setup_group.h"
#include "orchestrator/results/impl/stored_run.h"

namespace mushy::results {

using internal::Handle;

namespace {

constexpr uint32_t kLayoutVersion = 1;

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The setup's interface is increment 0 whatever the reply says.
mushy::v1::InterfaceState at_increment_zero(const mushy::v1::InterfaceState& iface) {
  mushy::v1::InterfaceState s = iface;
  s.set_increment(0);
  return s;
}

}  // namespace

// The writer's state: one member per group of the file (docs/results_layout.md).
struct ResultsWriter::Impl {
  Handle file;
  internal::MetricSeries metrics;                    // /metrics
  internal::InterfaceSeries interface;               // /interface
  internal::DistributionSeries distribution;         // /distribution
  internal::CropSeries crop;                         // /crop
  std::optional<internal::CouplingSeries> coupling;  // /coupling, from the first record
  internal::FemMeshes meshes;                        // /fem/mesh_NNNN
  internal::FrameSeries frames;                      // /frames/frame_NNNN
  bool setup_done = false;
  bool setup_dies_known = false;  // the FEM setup reply gave the die positions
  int64_t last_increment = -1;
  uint64_t increments = 0;
  std::string status;
  int uncaught_at_construction = 0;

  void check_numbering(const mushy::v1::InterfaceState& iface,
                       const mushy::v1::DemReport& report) const;
  void append_coupling(int64_t k, const CouplingRecord& c);
  void finish_increment(int64_t k);
  void write_frame(const mushy::v1::Frame& frame, const mushy::v1::InterfaceState& iface,
                   double reduction, bool dies_known);
};

ResultsWriter::ResultsWriter(const std::filesystem::path& h5, const RunInfo& info)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.uncaught_at_construction = std::uncaught_exceptions();
  if (h5.has_parent_path() && !std::filesystem::exists(h5.parent_path())) {
    throw std::invalid_argument("results: directory " + h5.parent_path().string() +
                                " does not exist");
  }
  m.file = internal::create_file(h5);
  const hid_t root = m.file.get();
  internal::write_attribute(root, "format", std::string("mushy-results"));
  internal::write_attribute(root, "layout_version", kLayoutVersion);
  internal::write_attribute(root, "run_name", info.run_name);
  internal::write_attribute(root, "mode", info.mode);
  internal::write_attribute(root, "fem_backend", info.fem_backend);
  internal::write_attribute(root, "dem_backend", info.dem_backend);
  internal::write_attribute(root, "seed", info.seed);
  internal::write_attribute(root, "software_version", info.software_version);
  internal::write_attribute(root, "created", utc_now_iso8601());
  internal::write_attribute(root, "increments", uint64_t{0});
  m.status = "running";
  internal::write_attribute(root, "status", m.status);
  internal::write_string(root, "case", info.case_text);
  internal::write_string(root, "case_resolved", info.resolved_case);
  internal::write_strings(root, "overrides", info.overrides);
  internal::flush(root);
}

ResultsWriter::ResultsWriter() : impl_(std::make_unique<Impl>()) {}

ResultsWriter ResultsWriter::reopen(const std::filesystem::path& h5, std::uint32_t keep_through) {
  ResultsWriter w;
  Impl& m = *w.impl_;
  m.uncaught_at_construction = std::uncaught_exceptions();
  m.file = internal::open_file_readwrite(h5);
  const hid_t root = m.file.get();
  internal::check_results_file(root, h5);
  const auto complete = internal::complete_increments(root);
  if (keep_through > complete.back()) {
    throw std::runtime_error(h5.string() + ": cannot resume after increment " +
                             std::to_string(keep_through) + "; the file is complete only up to " +
                             std::to_string(complete.back()) +
                             (complete.back() == 0 ? " (setup only)" : ""));
  }
  const auto kept = static_cast<uint64_t>(
      std::upper_bound(complete.begin(), complete.end(), uint64_t{keep_through}) -
      complete.begin());
  internal::remove_after(root, keep_through, kept);

  // The writer's state as append_increment(keep_through) would have left it.
  m.metrics = internal::MetricSeries::open(root, kept);
  m.interface = internal::InterfaceSeries::open(root);
  m.distribution = internal::DistributionSeries::open(root);
  m.crop = internal::CropSeries::open(root);
  m.coupling = internal::CouplingSeries::open(root);
  m.frames = internal::FrameSeries::open(root);
  m.meshes = internal::FemMeshes::open(root);
  m.setup_done = true;
  m.last_increment = keep_through;
  m.increments = kept - 1;
  w.set_status("running");  // flushes
  return w;
}

ResumePoint read_resume_point(const std::filesystem::path& h5) {
  const Handle file = internal::open_file_readonly(h5);
  const hid_t root = file.get();
  internal::check_results_file(root, h5);
  ResumePoint p;
  p.info = internal::read_run_info(root);
  p.status = internal::read_string_attribute(root, "status");
  const auto complete = internal::complete_increments(root);
  p.completed = static_cast<std::uint32_t>(complete.back());
  p.pressures.resize(p.completed);
  if (internal::exists(root, "coupling/increment")) {
    std::vector<hsize_t> dims;
    const auto pressure = internal::read_doubles(root, "coupling/pressure", &dims);
    const auto increment = internal::read_doubles(root, "coupling/increment");
    const size_t width = dims.at(1);
    double previous = 0;
    for (size_t i = 0; i < increment.size() && (i + 1) * width <= pressure.size(); ++i) {
      const double k = increment[i];
      if (!(k > previous && k <= p.completed)) break;  // a record cut short, or after completed
      previous = k;
      const auto first = pressure.begin() + static_cast<std::ptrdiff_t>(i * width);
      p.pressures[static_cast<size_t>(k) - 1].assign(first,
                                                     first + static_cast<std::ptrdiff_t>(width));
    }
  }
  return p;
}

ResultsWriter::~ResultsWriter() {
  if (!impl_ || !impl_->file.valid()) return;
  try {
    if (impl_->status == "running" &&
        std::uncaught_exceptions() > impl_->uncaught_at_construction) {
      set_status("failed: results writer destroyed while an exception was propagating");
    }
  } catch (...) {
    // A destructor must not throw; the file keeps "running", which also reads as unfinished.
  }
}

ResultsWriter::ResultsWriter(ResultsWriter&&) noexcept = default;
ResultsWriter& ResultsWriter::operator=(ResultsWriter&&) noexcept = default;

void ResultsWriter::write_setup(const mushy::v1::SetupReply& fem,
                                const mushy::v1::SetupReply& dem) {
  Impl& m = *impl_;
  if (m.setup_done) throw std::logic_error("ResultsWriter::write_setup called twice");
  const hid_t root = m.file.get();
  // The packed frame is written last; check it first so a bad one leaves the file untouched.
  if (dem.frame().count() > 0) internal::FrameSeries::check_content(dem.frame());

  // Interface: row 0 of the history; segments fixed for the run.
  const auto& iface = fem.interface();
  const size_t nodes = internal::interface_nodes(iface, "write_setup (FEM interface)");
  const bool setup_mesh = m.meshes.is_new(iface, "write_setup (FEM interface)");
  m.interface = internal::InterfaceSeries::create(root, iface, nodes);
  internal::write_setup_group(root, fem, dem);
  m.metrics = internal::MetricSeries::create(root);
  // Without a capsule the FEM reply may still carry the die positions (no coords).
  m.setup_dies_known = nodes > 0 || fem.has_interface();
  const internal::MetricRow row = internal::setup_row(iface, dem.packing(), nodes > 0,
                                                      nodes > 0 || setup_mesh, m.setup_dies_known);
  // The dies' angle is the case's, fixed for the run [spec 4]; 0 (flat) without an FEM.
  internal::write_attribute(root, "die_angle", iface.die_angle());
  if (setup_mesh) m.meshes.store(root, at_increment_zero(iface));
  m.interface.append(iface);
  m.metrics.append(row);

  m.setup_done = true;
  m.last_increment = 0;
  internal::flush(root);

  if (dem.frame().count() > 0) {
    m.write_frame(dem.frame(), at_increment_zero(iface), iface.reduction(), m.setup_dies_known);
  }
}

void ResultsWriter::append_increment(const mushy::v1::InterfaceState& iface,
                                     const mushy::v1::DemReport& report, const IncrementTimes& t,
                                     const CouplingRecord* coupling) {
  Impl& m = *impl_;
  // Everything is checked before the first write, so a bad increment leaves the file untouched.
  m.check_numbering(iface, report);
  const int64_t k = iface.increment();
  m.interface.check(iface, k);
  const bool mesh = m.meshes.is_new(iface, "append_increment");
  internal::CropSeries::check(report);
  m.distribution.check(report.distribution());
  if (coupling != nullptr) {
    internal::CouplingSeries::check(*coupling, static_cast<uint64_t>(k),
                                    m.coupling ? m.coupling->width() : 0);
  }

  const hid_t root = m.file.get();
  m.distribution.append(root, report.distribution(), m.increments);
  m.crop.append(root, report);
  const bool capsule = m.interface.nodes() > 0;
  internal::MetricRow row =
      internal::increment_row(iface, report, t, capsule, capsule || !m.meshes.empty() || mesh);
  if (coupling != nullptr) {
    internal::set_coupling(row, *coupling);
    m.append_coupling(k, *coupling);
  }
  if (mesh) m.meshes.store(root, iface);
  m.interface.append(iface);
  m.metrics.append(row);  // /metrics/increment last: it marks the row complete
  m.finish_increment(k);
}

void ResultsWriter::Impl::check_numbering(const mushy::v1::InterfaceState& iface,
                                          const mushy::v1::DemReport& report) const {
  if (!setup_done) {
    throw std::logic_error("ResultsWriter::append_increment called before write_setup");
  }
  const int64_t k = iface.increment();
  if (report.increment() != iface.increment()) {
    throw std::invalid_argument(
        "append_increment: the DEM report is for increment " + std::to_string(report.increment()) +
        " but the interface for increment " + std::to_string(iface.increment()));
  }
  if (k <= last_increment) {
    throw std::invalid_argument("append_increment: increment " + std::to_string(k) +
                                " does not follow increment " + std::to_string(last_increment) +
                                " (must increase)");
  }
}

void ResultsWriter::Impl::append_coupling(int64_t k, const CouplingRecord& c) {
  if (!coupling) coupling = internal::CouplingSeries::create(file.get(), c.pressure.size());
  coupling->append(static_cast<uint64_t>(k), c);
}

void ResultsWriter::Impl::finish_increment(int64_t k) {
  last_increment = k;
  ++increments;
  internal::write_attribute(file.get(), "increments", increments);
  internal::flush(file.get());
}

void ResultsWriter::write_frame(const mushy::v1::Frame& frame,
                                const mushy::v1::InterfaceState& iface, double reduction) {
  if (!impl_->setup_done) {
    throw std::logic_error("ResultsWriter::write_frame called before write_setup");
  }
  impl_->write_frame(frame, iface, reduction, /*dies_known=*/true);
}

void ResultsWriter::Impl::write_frame(const mushy::v1::Frame& frame,
                                      const mushy::v1::InterfaceState& iface, double reduction,
                                      bool dies_known) {
  const auto checked = frames.check(frame, iface);
  const bool mesh = meshes.is_new(iface, "write_frame");
  const hid_t root = file.get();
  frames.write(root, checked, frame, iface, reduction, dies_known);
  if (mesh) meshes.store(root, iface);
  internal::flush(root);
}

void ResultsWriter::set_status(const std::string& status) {
  if (status != "running" && status != "completed" && !status.starts_with("failed: ")) {
    throw std::invalid_argument("set_status: \"" + status +
                                "\" is not a status; use \"running\", \"completed\" or "
                                "\"failed: <message>\"");
  }
  internal::write_attribute(impl_->file.get(), "status", status);
  impl_->status = status;
  internal::flush(impl_->file.get());
}

}  // namespace mushy::results
