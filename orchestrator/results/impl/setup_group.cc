#include "orchestrator/results/impl/setup_group.h"

#include <cstdint>

#include "orchestrator/results/impl/h5.h"

namespace mushy::results::internal {
namespace {

// /setup/parameters/<name>: key -> value as the service echoed it (canonical text).
void write_parameters(hid_t parameters, const char* name, const mushy::v1::SetupReply& r) {
  if (r.parameters().empty()) return;
  Handle g = create_group(parameters, name);
  for (const auto& p : r.parameters()) write_attribute(g.get(), p.key(), p.value());
}

}  // namespace

void write_setup_group(hid_t file, const mushy::v1::SetupReply& fem,
                       const mushy::v1::SetupReply& dem) {
  const auto& p = dem.packing();
  Handle setup = create_group(file, "setup");
  if (!fem.parameters().empty() || !dem.parameters().empty()) {
    Handle parameters = create_group(setup.get(), "parameters");
    write_parameters(parameters.get(), "fem", fem);
    write_parameters(parameters.get(), "dem", dem);
  }
  write_attribute(setup.get(), "grain_count", uint64_t{dem.frame().count()});
  if (dem.threads() > 0) write_attribute(setup.get(), "dem_threads", uint32_t{dem.threads()});
  // Axisymmetric (3D) runs say so; absent means plane strain (2D files stay as they were).
  if (dem.frame().dimension() == 3) write_attribute(setup.get(), "dimension", uint32_t{3});
  Handle g = create_group(setup.get(), "packing");
  const hid_t id = g.get();
  write_attribute(id, "steps", uint64_t{p.steps()});
  write_attribute(id, "wall_time", p.wall_time());
  write_attribute(id, "max_overlap", p.max_overlap());
  write_attribute(id, "mean_overlap", p.mean_overlap());
  write_attribute(id, "residual_force", p.residual_force());
  write_attribute(id, "solid_fraction", p.solid_fraction());
  write_attribute(id, "alignment", p.alignment());
  write_attribute(id, "converged", p.converged());
  write_attribute(id, "grain_minor_semi_axis", p.grain_minor_semi_axis());
  write_attribute(id, "time_step", p.time_step());
  write_attribute(id, "critical_time_step", p.critical_time_step());
}

}  // namespace mushy::results::internal
