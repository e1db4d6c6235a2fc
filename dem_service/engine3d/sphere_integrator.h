#pragma once
// The step's integration for grains of an isotropic kernel (spheres): symplectic Euler for
// translation and rigid_body.h's isotropic rotation (ω += T Δt / I, q ← renormalised
// r(ω Δt) ⊗ q with the small-angle series of Quaternion::from_rotation_vector), written out
// operation for operation in one loop over plain arrays without calls or branches (selects
// only), while every result stays bit-identical to Engine3D's general loop
// (tests/dem3d/sphere_integrator_test.cc checks it). GCC 12 does not vectorise it (errno of
// sqrt, and the selects' arms it will not speculate); the gain is the inlined straight line.
// Grains the loop cannot take are left as they were and redone by the general routine
// afterwards: those whose inertia is not isotropic (a placed or restored state), and the
// rotation of those turning by θ² ≥ 1e-6 per step (the series' limit).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dem_service/engine3d/rigid_body.h"
#include "dem_service/particles/particles3d.h"

namespace mushy::dem3d {

// Grains [begin, end) (each on its own: any split gives the same bits). Returns the number of
// grains left to the general routine.
inline std::size_t integrate_spheres_fast(Particles3D& p, double dt, std::size_t begin = 0,
                                          std::size_t end = static_cast<std::size_t>(-1)) {
  const std::size_t n = std::min(end, p.size());
  double* __restrict x = p.x.data();
  double* __restrict y = p.y.data();
  double* __restrict z = p.z.data();
  double* __restrict vx = p.vx.data();
  double* __restrict vy = p.vy.data();
  double* __restrict vz = p.vz.data();
  double* __restrict wx = p.wx.data();
  double* __restrict wy = p.wy.data();
  double* __restrict wz = p.wz.data();
  double* __restrict qw = p.qw.data();
  double* __restrict qx = p.qx.data();
  double* __restrict qy = p.qy.data();
  double* __restrict qz = p.qz.data();
  const double* __restrict fx = p.fx.data();
  const double* __restrict fy = p.fy.data();
  const double* __restrict fz = p.fz.data();
  const double* __restrict tx = p.tx.data();
  const double* __restrict ty = p.ty.data();
  const double* __restrict tz = p.tz.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict i_perp = p.i_perp.data();
  const double* __restrict i_axis = p.i_axis.data();
  std::size_t left = 0;  // grains for the general routine
  // Δt / m and Δt / I of the previous grain, kept while they repeat (grains of one size): two
  // of the loop's seven divisions, the same values.
  double last_m = std::nan(""), inv_m = 0.0, last_i = std::nan(""), k = 0.0;
  for (std::size_t i = begin; i < n; ++i) {
    if (!(mass[i] == last_m)) last_m = mass[i], inv_m = dt / last_m;
    vx[i] += fx[i] * inv_m;
    vy[i] += fy[i] * inv_m;
    vz[i] += fz[i] * inv_m;
    x[i] += vx[i] * dt;
    y[i] += vy[i] * dt;
    z[i] += vz[i] * dt;
    const bool iso = i_perp[i] == i_axis[i];
    if (!(i_perp[i] == last_i)) last_i = i_perp[i], k = dt / last_i;
    const double w0x = wx[i], w0y = wy[i], w0z = wz[i];
    const double ox = w0x + tx[i] * k, oy = w0y + ty[i] * k, oz = w0z + tz[i] * k;
    const double hx = ox * dt, hy = oy * dt, hz = oz * dt;
    const double t2 = hx * hx + hy * hy + hz * hz;
    const bool small = iso & (t2 < 1e-6);
    const double c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0;
    const double s = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0;
    const double rw = c, rx = s * hx, ry = s * hy, rz = s * hz;
    const double aw = qw[i], ax = qx[i], ay = qy[i], az = qz[i];
    const double nw = rw * aw - rx * ax - ry * ay - rz * az;
    const double nx = rw * ax + rx * aw + ry * az - rz * ay;
    const double ny = rw * ay - rx * az + ry * aw + rz * ax;
    const double nz = rw * az + rx * ay - ry * ax + rz * aw;
    const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    wx[i] = iso ? ox : w0x;
    wy[i] = iso ? oy : w0y;
    wz[i] = iso ? oz : w0z;
    qw[i] = small ? nw * inv : aw;
    qx[i] = small ? nx * inv : ax;
    qy[i] = small ? ny * inv : ay;
    qz[i] = small ? nz * inv : az;
    left += small ? 0 : 1;
  }
  if (left == 0) return 0;
  for (std::size_t i = begin; i < n; ++i) {
    if (i_perp[i] != i_axis[i]) {
      Quaternion q = p.orientation(i);
      Vec3 w = p.omega(i);
      rotate_rigid_body(q, w, p.torque(i), p.inertia(i), dt);
      p.set_orientation(i, q);
      p.set_omega(i, w);
      continue;
    }
    const Vec3 w = p.omega(i);
    if (norm2(w * dt) < 1e-6) continue;
    p.set_orientation(i, renormalized(Quaternion::from_rotation_vector(w * dt) * p.orientation(i)));
  }
  return left;
}

}  // namespace mushy::dem3d
