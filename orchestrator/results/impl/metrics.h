// The per-increment metric series of /metrics: one row struct and the table of its columns, so
// the writer, the readers and docs/results_layout.md agree on names and units.
#pragma once

#include <array>
#include <limits>

namespace mushy::results::internal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct MetricRow {
  double increment = kNaN, time = kNaN, reduction = kNaN, magnet_reduction = kNaN;
  double alignment = kNaN, alignment_cropped = kNaN, crop_loss = kNaN;
  double magnet_pressure = kNaN, die_load = kNaN, magnet_volume = kNaN;
  double upper_die = kNaN, lower_die = kNaN, mesh_quality = kNaN, remeshes = kNaN;
  double mean_interface_pressure = kNaN, interface_force = kNaN;
  // With the cavity liquid's bulk response: the two parts of mean_interface_pressure.
  double contact_pressure = kNaN, cavity_liquid_pressure = kNaN, cavity_liquid_volume = kNaN;
  double kinetic_energy = kNaN, elastic_energy = kNaN, energy_ratio = kNaN;
  double inertial_number = kNaN;
  double contacts = kNaN, wall_contacts = kNaN, max_overlap = kNaN, mean_overlap = kNaN;
  double contact_failures = kNaN, contact_evaluations = kNaN, drag_guard_hits = kNaN;
  double dem_steps = kNaN, dem_time_step = kNaN, solid_fraction = kNaN;
  double wall_fem = kNaN, wall_dem = kNaN, wall_transport = kNaN, wall_total = kNaN;
  double dem_time_neighbour = kNaN, dem_time_contact = kNaN, dem_time_liquid = kNaN;
  double dem_time_integrate = kNaN, dem_time_total = kNaN;
  double dem_time = kNaN;
  // DemReport.liquid (liquid-cell models only).
  double liquid_cells = kNaN, liquid_active_cells = kNaN, liquid_free_surface_cells = kNaN;
  double liquid_volume = kNaN, billet_volume = kNaN;
  double liquid_mean_pressure = kNaN, liquid_max_pressure = kNaN, liquid_rebuilds = kNaN;
  double dem_time_triangulation = kNaN, dem_time_pressure = kNaN;
  // CouplingRecord (two-way coupling only): converged is 1/0, pressure the mean of what the FEM
  // took.
  double coupling_iterations = kNaN, coupling_pressure_residual = kNaN;
  double coupling_displacement_change = kNaN, coupling_converged = kNaN, coupling_pressure = kNaN;
};

struct MetricColumn {
  const char* name;
  const char* unit;
  double MetricRow::*field;
};

// "increment" is last: the writer appends in this order, so the length of /metrics/increment
// counts the rows that are complete in every series.
inline constexpr std::array kMetricColumns = {
    MetricColumn{"time", "s", &MetricRow::time},
    MetricColumn{"reduction", "1", &MetricRow::reduction},
    MetricColumn{"magnet_reduction", "1", &MetricRow::magnet_reduction},
    MetricColumn{"alignment", "1", &MetricRow::alignment},
    MetricColumn{"alignment_cropped", "1", &MetricRow::alignment_cropped},
    MetricColumn{"crop_loss", "1", &MetricRow::crop_loss},
    MetricColumn{"magnet_pressure", "Pa", &MetricRow::magnet_pressure},
    MetricColumn{"die_load", "N", &MetricRow::die_load},
    MetricColumn{"magnet_volume", "m^3", &MetricRow::magnet_volume},
    MetricColumn{"upper_die", "m", &MetricRow::upper_die},
    MetricColumn{"lower_die", "m", &MetricRow::lower_die},
    MetricColumn{"mesh_quality", "1", &MetricRow::mesh_quality},
    MetricColumn{"remeshes", "1", &MetricRow::remeshes},
    MetricColumn{"mean_interface_pressure", "Pa", &MetricRow::mean_interface_pressure},
    MetricColumn{"interface_force", "N", &MetricRow::interface_force},
    MetricColumn{"contact_pressure", "Pa", &MetricRow::contact_pressure},
    MetricColumn{"cavity_liquid_pressure", "Pa", &MetricRow::cavity_liquid_pressure},
    MetricColumn{"cavity_liquid_volume", "m^3", &MetricRow::cavity_liquid_volume},
    MetricColumn{"kinetic_energy", "J", &MetricRow::kinetic_energy},
    MetricColumn{"elastic_energy", "J", &MetricRow::elastic_energy},
    MetricColumn{"energy_ratio", "1", &MetricRow::energy_ratio},
    MetricColumn{"inertial_number", "1", &MetricRow::inertial_number},
    MetricColumn{"contacts", "1", &MetricRow::contacts},
    MetricColumn{"wall_contacts", "1", &MetricRow::wall_contacts},
    MetricColumn{"max_overlap", "1", &MetricRow::max_overlap},
    MetricColumn{"mean_overlap", "1", &MetricRow::mean_overlap},
    MetricColumn{"contact_failures", "1", &MetricRow::contact_failures},
    MetricColumn{"contact_evaluations", "1", &MetricRow::contact_evaluations},
    MetricColumn{"drag_guard_hits", "1", &MetricRow::drag_guard_hits},
    MetricColumn{"dem_steps", "1", &MetricRow::dem_steps},
    MetricColumn{"dem_time_step", "s", &MetricRow::dem_time_step},
    MetricColumn{"solid_fraction", "1", &MetricRow::solid_fraction},
    MetricColumn{"wall_fem", "s", &MetricRow::wall_fem},
    MetricColumn{"wall_dem", "s", &MetricRow::wall_dem},
    MetricColumn{"wall_transport", "s", &MetricRow::wall_transport},
    MetricColumn{"wall_total", "s", &MetricRow::wall_total},
    MetricColumn{"dem_time_neighbour", "s", &MetricRow::dem_time_neighbour},
    MetricColumn{"dem_time_contact", "s", &MetricRow::dem_time_contact},
    MetricColumn{"dem_time_liquid", "s", &MetricRow::dem_time_liquid},
    MetricColumn{"dem_time_integrate", "s", &MetricRow::dem_time_integrate},
    MetricColumn{"dem_time_total", "s", &MetricRow::dem_time_total},
    MetricColumn{"dem_time", "s", &MetricRow::dem_time},
    MetricColumn{"liquid_cells", "1", &MetricRow::liquid_cells},
    MetricColumn{"liquid_active_cells", "1", &MetricRow::liquid_active_cells},
    MetricColumn{"liquid_free_surface_cells", "1", &MetricRow::liquid_free_surface_cells},
    MetricColumn{"liquid_volume", "m^3", &MetricRow::liquid_volume},
    MetricColumn{"billet_volume", "m^3", &MetricRow::billet_volume},
    MetricColumn{"liquid_mean_pressure", "Pa", &MetricRow::liquid_mean_pressure},
    MetricColumn{"liquid_max_pressure", "Pa", &MetricRow::liquid_max_pressure},
    MetricColumn{"liquid_rebuilds", "1", &MetricRow::liquid_rebuilds},
    MetricColumn{"dem_time_triangulation", "s", &MetricRow::dem_time_triangulation},
    MetricColumn{"dem_time_pressure", "s", &MetricRow::dem_time_pressure},
    MetricColumn{"coupling_iterations", "1", &MetricRow::coupling_iterations},
    MetricColumn{"coupling_pressure_residual", "1", &MetricRow::coupling_pressure_residual},
    MetricColumn{"coupling_displacement_change", "1", &MetricRow::coupling_displacement_change},
    MetricColumn{"coupling_converged", "1", &MetricRow::coupling_converged},
    MetricColumn{"coupling_pressure", "Pa", &MetricRow::coupling_pressure},
    MetricColumn{"increment", "1", &MetricRow::increment},
};

}  // namespace mushy::results::internal
