#include "orchestrator/results/impl/metric_series.h"

#include <string>

#include "orchestrator/results/impl/coupling_series.h"

namespace mushy::results::internal {
namespace {

double optional_value(bool has, double value) {
  return has ? value : kNaN;
}

// The liquid cells' columns (DemReport.liquid, or PackingReport.liquid at 0 %).
void set_liquid(MetricRow& row, const mushy::v1::LiquidReport& l) {
  row.liquid_cells = l.cells();
  row.liquid_active_cells = l.active();
  row.liquid_free_surface_cells = l.free_surface();
  row.liquid_volume = l.liquid_volume();
  row.billet_volume = l.billet_volume();
  row.liquid_mean_pressure = l.mean_pressure();
  row.liquid_max_pressure = l.max_pressure();
  row.liquid_rebuilds = static_cast<double>(l.rebuilds());
  row.dem_time_triangulation = l.triangulation_time();
  row.dem_time_pressure = l.pressure_time();
}

// The columns of the FEM's state: the capsule (when there is one) and the dies.
void set_fem(MetricRow& row, const mushy::v1::InterfaceState& iface, bool capsule, bool remeshes) {
  row.time = iface.time();
  row.reduction = iface.reduction();
  // Without a capsule the grains are the workpiece: its reduction is theirs.
  row.magnet_reduction = iface.has_magnet_reduction() ? iface.magnet_reduction()
                         : capsule                    ? kNaN
                                                      : iface.reduction();
  row.magnet_pressure = optional_value(iface.has_magnet_pressure(), iface.magnet_pressure());
  row.die_load = optional_value(iface.has_die_load(), iface.die_load());
  if (capsule) {  // without a capsule the state has only the die positions
    row.magnet_volume = iface.magnet_volume();
    row.mesh_quality = iface.mesh_quality();
  }
  if (remeshes) row.remeshes = iface.remeshes();
}

// The DEM's wall time split of an increment (DemReport.timings).
void set_dem_timings(MetricRow& row, const mushy::v1::DemReport& report) {
  row.dem_time_neighbour = report.timings().neighbour();
  row.dem_time_contact = report.timings().contact();
  row.dem_time_liquid = report.timings().liquid();
  row.dem_time_integrate = report.timings().integrate();
  row.dem_time_total = report.timings().total();
}

}  // namespace

MetricSeries MetricSeries::create(hid_t file) {
  MetricSeries s;
  s.group_ = create_group(file, "metrics");
  for (const auto& col : kMetricColumns) s.add(col);
  return s;
}

MetricSeries MetricSeries::open(hid_t file, uint64_t rows) {
  MetricSeries s;
  s.group_ = open_group(file, "metrics");
  for (const auto& col : kMetricColumns) {
    if (exists(file, std::string("metrics/") + col.name)) {
      s.series_.push_back(AppendableDataset::open(s.group_.get(), col.name, H5T_NATIVE_DOUBLE));
      continue;
    }
    s.add(col);
    for (uint64_t i = 0; i < rows; ++i) s.series_.back().append(&kNaN);
  }
  return s;
}

void MetricSeries::add(const MetricColumn& col) {
  series_.emplace_back(group_.get(), col.name, std::vector<hsize_t>{}, H5T_IEEE_F64LE,
                       H5T_NATIVE_DOUBLE, 256);
  write_attribute(series_.back().id(), "unit", std::string(col.unit));
}

void MetricSeries::append(const MetricRow& row) {
  for (size_t i = 0; i < kMetricColumns.size(); ++i) {
    const double v = row.*(kMetricColumns[i].field);
    series_[i].append(&v);
  }
}

MetricRow setup_row(const mushy::v1::InterfaceState& iface, const mushy::v1::PackingReport& p,
                    bool capsule, bool remeshes, bool dies_known) {
  MetricRow row;
  row.increment = 0;
  set_fem(row, iface, capsule, remeshes);
  if (dies_known) {
    row.upper_die = iface.upper_die();
    row.lower_die = iface.lower_die();
  }
  row.alignment = p.alignment();  // [2.8] at 0 %
  row.max_overlap = p.max_overlap();
  row.mean_overlap = p.mean_overlap();
  row.dem_steps = static_cast<double>(p.steps());
  row.dem_time_step = p.time_step();
  row.solid_fraction = p.solid_fraction();
  if (p.has_liquid()) set_liquid(row, p.liquid());
  return row;
}

MetricRow increment_row(const mushy::v1::InterfaceState& iface, const mushy::v1::DemReport& report,
                        const IncrementTimes& t, bool capsule, bool remeshes) {
  MetricRow row;
  row.increment = static_cast<double>(iface.increment());
  set_fem(row, iface, capsule, remeshes);
  row.upper_die = iface.upper_die();
  row.lower_die = iface.lower_die();
  row.alignment = report.alignment();                  // [2.8]
  row.alignment_cropped = report.alignment_cropped();  // [3.3]
  row.crop_loss = report.crop_loss();                  // [3.1]
  row.mean_interface_pressure = report.mean_interface_pressure();
  row.interface_force = report.interface_force();
  if (report.has_liquid_pressure()) {
    row.contact_pressure = report.contact_pressure();
    row.cavity_liquid_pressure = report.liquid_pressure();
    row.cavity_liquid_volume = report.liquid_volume();
  }
  row.kinetic_energy = report.kinetic_energy();
  row.elastic_energy = report.elastic_energy();
  row.energy_ratio = report.energy_ratio();
  row.inertial_number = report.inertial_number();
  row.contacts = report.contacts();
  row.wall_contacts = report.wall_contacts();
  row.max_overlap = report.max_overlap();
  row.mean_overlap = report.mean_overlap();
  row.contact_failures = static_cast<double>(report.contact_failures());
  row.contact_evaluations = static_cast<double>(report.contact_evaluations());
  row.drag_guard_hits = static_cast<double>(report.drag_guard_hits());
  row.dem_steps = static_cast<double>(report.steps());
  row.dem_time_step = report.time_step();
  row.solid_fraction = report.solid_fraction();
  row.wall_fem = t.fem;
  row.wall_dem = t.dem;
  row.wall_transport = t.transport;
  row.wall_total = t.total;
  set_dem_timings(row, report);
  row.dem_time = report.time();
  if (report.has_liquid()) set_liquid(row, report.liquid());
  return row;
}

void set_coupling(MetricRow& row, const CouplingRecord& c) {
  row.coupling_iterations = c.iterations;
  row.coupling_pressure_residual = c.pressure_residual;
  row.coupling_displacement_change = c.displacement_change;
  row.coupling_converged = c.converged ? 1.0 : 0.0;
  row.coupling_pressure = mean_pressure(c);
}

}  // namespace mushy::results::internal
