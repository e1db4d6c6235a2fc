#include "dem_service/service3d/frame3d.h"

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

}  // namespace mushy::dem
