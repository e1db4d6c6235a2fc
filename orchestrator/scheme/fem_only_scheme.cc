#include "orchestrator/scheme/fem_only_scheme.h"

#include <cmath>

namespace mushy::orchestrator {
namespace {

v1::DemReport no_dem_report(const v1::InterfaceState& iface) {
  v1::DemReport r;
  // Every double of the report (top level) NaN.
  const auto* d = r.GetDescriptor();
  const auto* refl = r.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const auto* f = d->field(i);
    if (f->cpp_type() == google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE && !f->is_repeated())
      refl->SetDouble(&r, f, std::nan(""));
  }
  r.set_increment(iface.increment());
  r.set_reduction(iface.reduction());
  r.set_time(iface.time());
  return r;
}

}  // namespace

void FemOnlyScheme::start(StrokeServices& s) {
  s.note("  no DEM (run.mode = fem-only): the capsule FEM alone");
}

Increment FemOnlyScheme::advance(StrokeServices& s, std::uint32_t k) {
  const auto t0 = Clock::now();
  Increment inc;
  s.stage("fem_advance");
  inc.interface = s.fem_advance(k);
  inc.fem_time = seconds_since(t0);
  inc.report = no_dem_report(inc.interface);
  return inc;
}

}  // namespace mushy::orchestrator
