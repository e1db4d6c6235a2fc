#include "tests/results/synthetic_run_3d.h"

#include <algorithm>
#include <cmath>

#include "orchestrator/results/results_writer.h"

namespace mushy::results::testing {
namespace {

std::array<double, 3> unit(double x, double y, double z) {
  const double l = std::sqrt(x * x + y * y + z * z);
  return {x / l, y / l, z / l};
}

// The rotation from +z to n as a quaternion (w, x, y, z): about ez × n by acos(n_z).
std::array<double, 4> quaternion_to(const std::array<double, 3>& n) {
  const double angle = std::acos(std::clamp(n[2], -1.0, 1.0));
  const double cx = -n[1], cy = n[0];
  const double l = std::hypot(cx, cy);
  if (l < 1e-15) return {n[2] > 0 ? 1.0 : 0.0, n[2] > 0 ? 0.0 : 1.0, 0, 0};
  const double s = std::sin(angle / 2);
  return {std::cos(angle / 2), s * cx / l, s * cy / l, 0};
}

}  // namespace

const std::array<Grain3d, kGrains3d>& grains_3d() {
  static const std::array<Grain3d, kGrains3d> g = {{
      {{-2.5e-3, 0, 1.5e-3}, {1, 0, 0}, 1e-3, 0.5e-3},                               // |sin φ| 1
      {{2.5e-3, 0.2e-3, 1.5e-3}, {0, 0, 1}, 1e-3, 0.5e-3},                           // 0
      {{-2.5e-3, 0, 4.5e-3}, unit(1, 0, 1), 1e-3, 0.5e-3},                           // 0.707
      {{2.5e-3, -0.1e-3, 4.5e-3}, unit(0.3, 0.5, 0.8), 1e-3, 0.5e-3},                // 0.589
      {{0, 3e-3, 4.5e-3}, unit(0.35, 0, std::sqrt(1 - 0.35 * 0.35)), 1e-3, 0.5e-3},  // off
      {{-1e-3, -1e-3, 2.5e-3}, {0, 0, 1}, 0.2e-3, 0.2e-3},  // the liquid's small spheres
      {{1e-3, -1e-3, 2.5e-3}, {0, 0, 1}, 0.2e-3, 0.2e-3},
      {{0, 1e-3, 1.5e-3}, {0, 0, 1}, 0.2e-3, 0.2e-3},
      {{0, 1e-3, 3.5e-3}, {0, 0, 1}, 0.2e-3, 0.2e-3},
  }};
  return g;
}

double sin_phi_3d_of(int grain) {
  const auto& n = grains_3d()[static_cast<size_t>(grain)].axis;
  return std::sqrt(1 - n[2] * n[2]);
}

SyntheticRun run_3d() {
  SyntheticRun s;
  s.fem_mesh = true;
  s.increments = kIncrements3d;
  s.frame_increments = {2, 3};
  return s;
}

mushy::v1::Frame frame_3d(int k, bool liquid, bool with_quaternion, bool with_axis) {
  mushy::v1::Frame f;
  f.set_dimension(3);
  f.set_count(kGrains3d);
  for (int i = 0; i < kGrains3d; ++i) {
    const auto& g = grains_3d()[static_cast<size_t>(i)];
    for (double c : g.centre) f.add_position(c);
    for (int c = 0; c < 3; ++c) f.add_velocity(0.001 * i + 0.0001 * c - 0.002 * k);
    for (int c = 0; c < 3; ++c) f.add_omega(0.1 * i - 0.01 * c + 0.05 * k);
    for (int c = 0; c < 3; ++c) f.add_force(1.0 * i + 0.5 * c + k);
    f.add_semi_axes(g.a);
    f.add_semi_axes(g.b);
    if (with_quaternion) {
      for (double q : quaternion_to(g.axis)) f.add_quaternion(q);
    }
    if (with_axis) {
      for (double c : g.axis) f.add_axis(c);
    }
  }
  if (liquid) {
    auto* l = f.mutable_liquid();
    l->set_vertices_per_cell(4);
    for (int c = 0; c < kTets; ++c) {
      for (uint32_t v : kTetVertices[c]) l->add_vertices(v);
      l->add_pressure(tet_pressure(c, k));
      l->add_solid_fraction(0.5 + 0.1 * c);
      l->add_status(kTetStatus[c]);
    }
  }
  return f;
}

mushy::v1::DemReport report_3d(int k) {
  auto rep = report(run_3d(), k);
  rep.set_crop_loss(std::nan(""));  // no crop loss in 3D
  if (k >= 2) {
    auto* d = rep.mutable_distribution();
    for (int row = 0; row < kGrid; ++row) {
      for (int col = 0; col < kGrid; ++col) d->add_solid_fraction(grid_solid_fraction(k, row, col));
    }
  }
  return rep;
}

void write_run_3d(const std::filesystem::path& h5) {
  const SyntheticRun s = run_3d();
  RunInfo info = run_info();
  info.fem_backend = "dealii";
  info.dem_backend = "spheroid-3d";
  ResultsWriter w(h5, info);
  auto dem = dem_setup(s);
  *dem.mutable_frame() = frame_3d(0, false);
  dem.mutable_packing()->set_alignment(0.78);
  w.write_setup(fem_setup(s), dem);
  for (int k = 1; k <= kIncrements3d; ++k) {
    w.append_increment(interface(s, k), report_3d(k), times(k));
    if (k >= 2) w.write_frame(frame_3d(k, k == 3), interface(s, k), reduction(s, k));
  }
  w.set_status("completed");
}

}  // namespace mushy::results::testing
