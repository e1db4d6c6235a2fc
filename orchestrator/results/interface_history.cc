#include "orchestrator/results/interface_history.h"

#include <cmath>
#include <stdexcept>

#include "orchestrator/results/impl/h5.h"
#include "orchestrator/results/impl/results_file.h"

namespace mushy::results {

InterfaceHistory::InterfaceHistory(const std::filesystem::path& h5) {
  const internal::ResultsFile f(h5);
  if (!internal::exists(f.id(), "interface/coords"))
    throw std::runtime_error(h5.string() +
                             " has no capsule interface (/interface): replay needs a one-way run "
                             "with a capsule, not a billet or fem-only run");
  rows_ = f.rows();
  std::vector<hsize_t> dims;
  coords_ = internal::read_doubles(f.id(), "interface/coords", &dims);
  if (dims.size() != 3 || dims[0] < rows_ || dims[2] != 2)
    throw std::runtime_error(h5.string() + ": /interface/coords is not [rows, nodes, 2]");
  nodes_ = dims[1];
  for (const double s : internal::read_doubles(f.id(), "interface/segments"))
    segments_.push_back(static_cast<std::uint32_t>(s));
  time_ = f.metric("time");
  reduction_ = f.metric("reduction");
  magnet_volume_ = f.metric("magnet_volume");
  magnet_pressure_ = f.metric("magnet_pressure");
  die_load_ = f.metric("die_load");
  mesh_quality_ = f.metric("mesh_quality");
  upper_die_ = f.metric("upper_die");
  lower_die_ = f.metric("lower_die");
  remeshes_ = f.metric("remeshes");
  die_angle_ = f.die_angle();
  // Absent in files of protocol version 1 (a whole section also in axisymmetry): the DEM then
  // refuses the replayed states by name.
  meridian_ = f.number_attribute("/interface", "meridian") == 1.0;
  status_ = f.attribute("status");
}

v1::InterfaceState InterfaceHistory::at(std::uint32_t k) const {
  if (k >= rows_)
    throw std::out_of_range("replay: increment " + std::to_string(k) + " is past the " +
                            std::to_string(rows_ - 1) + " recorded");
  const auto value = [k](const std::vector<double>& v) {
    return k < v.size() ? v[k] : std::nan("");
  };
  v1::InterfaceState s;
  s.set_increment(k);
  s.set_time(value(time_));
  s.set_reduction(value(reduction_));
  s.set_dimension_nodes(2);
  s.set_meridian(meridian_);
  for (std::size_t i = 0; i < 2 * nodes_; ++i) s.add_coords(coords_[k * nodes_ * 2 + i]);
  for (const std::uint32_t v : segments_) s.add_segments(v);
  s.set_magnet_volume(value(magnet_volume_));
  if (std::isfinite(value(magnet_pressure_))) s.set_magnet_pressure(value(magnet_pressure_));
  if (std::isfinite(value(die_load_))) s.set_die_load(value(die_load_));
  s.set_mesh_quality(value(mesh_quality_));
  s.set_upper_die(value(upper_die_));
  s.set_lower_die(value(lower_die_));
  if (std::isfinite(value(remeshes_))) s.set_remeshes(static_cast<std::uint32_t>(value(remeshes_)));
  s.set_die_angle(die_angle_);
  return s;
}

}  // namespace mushy::results
