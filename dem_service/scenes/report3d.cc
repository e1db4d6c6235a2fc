#include "dem_service/scenes/report3d.h"

#include <algorithm>
#include <limits>

#include "dem_service/scenes/contract_fields.h"

namespace mushy::dem {

v1::Frame frame_of_3d(const dem3d::Particles3D& p, const liquid::LiquidCells3D* cells) {
  v1::Frame f;
  f.set_dimension(3);
  f.set_count(static_cast<std::uint32_t>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (double v : {p.x[i], p.y[i], p.z[i]}) f.add_position(v);
    for (double v : {p.vx[i], p.vy[i], p.vz[i]}) f.add_velocity(v);
    for (double v : {p.wx[i], p.wy[i], p.wz[i]}) f.add_omega(v);
    for (double v : {p.fx[i], p.fy[i], p.fz[i]}) f.add_force(v);
    for (double v : {p.qw[i], p.qx[i], p.qy[i], p.qz[i]}) f.add_quaternion(v);
    const dem3d::Vec3 e = p.axis(i);
    for (double v : {e.x, e.y, e.z}) f.add_axis(v);
    f.add_semi_axes(p.a[i]);
    f.add_semi_axes(p.b[i]);
  }
  if (cells) {
    const liquid::LiquidFrame3D c = cells->frame();
    auto* l = f.mutable_liquid();
    l->set_vertices_per_cell(4);
    for (std::uint32_t v : c.vertices) l->add_vertices(v);
    for (double v : c.pressure) l->add_pressure(v);
    for (double v : c.solid_fraction) l->add_solid_fraction(v);
    for (std::uint32_t v : c.status) l->add_status(v);
  }
  return f;
}

v1::DemReport grains_report_3d(const dem3d::IncrementStats3D& s, const dem3d::Measures3D& m,
                               const dem3d::GridRZ& g, const v1::InterfaceState& at, double time) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  v1::DemReport r;
  fill_grains_report(s, m, at, time, r);
  r.set_crop_loss(nan);  // the crop of [3.1] is a plane-strain measure
  r.set_alignment_cropped(nan);
  auto* d = r.mutable_distribution();
  d->set_nx(static_cast<std::uint32_t>(g.nr));
  d->set_ny(static_cast<std::uint32_t>(g.nz));
  for (double v : g.alignment) d->add_alignment(v);
  for (unsigned c : g.count) d->add_count(c);
  for (double v : g.solid_fraction) d->add_solid_fraction(v);
  d->set_x0(0.0);
  d->set_y0(g.z_lo);
  d->set_x1(g.r_max);
  d->set_y1(g.z_hi);
  return r;
}

}  // namespace mushy::dem
