#include "tests/results/synthetic_run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "orchestrator/results/results_writer.h"

namespace mushy::results::testing {
namespace {

struct Grain {
  double x, y, a, b, angle;
};
// At 0 % reduction; positions scale with the cavity.
constexpr Grain kGrainsAtZero[kGrains] = {{0.0, 4e-3, 2.5e-3, 1.2e-3, 0.3},
                                          {-3e-3, 1.5e-3, 0.8e-3, 0.4e-3, 1.2},
                                          {3e-3, 1.5e-3, 0.8e-3, 0.4e-3, -0.7},
                                          {-3e-3, 6.5e-3, 0.8e-3, 0.4e-3, 2.0},
                                          {3e-3, 6.5e-3, 0.8e-3, 0.4e-3, 0.0}};

// Billet grains at 0 % reduction (m): x spreads by 1 / (1 - r), y closes towards kBilletMid.
constexpr double kBilletAtZero[kBilletGrains][2] = {{-2e-3, 1e-3}, {2e-3, 1e-3}, {2e-3, 5e-3},
                                                    {-2e-3, 5e-3}, {0.0, 3e-3},  {5e-3, 3e-3}};

mushy::v1::Frame billet_frame(const SyntheticRun& s, int k) {
  const double r = reduction(s, k);
  mushy::v1::Frame f;
  f.set_count(kBilletGrains);
  for (int i = 0; i < kBilletGrains; ++i) {
    f.add_position(kBilletAtZero[i][0] / (1 - r));
    f.add_position(kBilletMid + (kBilletAtZero[i][1] - kBilletMid) * (1 - r));
    f.add_angle(0.1 * i + 0.05 * k);  // discs turn too; |sin φ| means nothing for them
    f.add_semi_axes(kBilletRadius);
    f.add_semi_axes(kBilletRadius);
  }
  if (s.liquid_frames) {
    auto* l = f.mutable_liquid();
    for (int c = 0; c < kLiquidCells; ++c) {
      for (uint32_t v : kCellVertices[c]) l->add_vertices(v);
      l->add_pressure(cell_pressure(s, c, k));
      l->add_solid_fraction(cell_solid_fraction(c, k));
      l->add_status(kCellStatus[c]);
    }
  }
  return f;
}

bool has_mesh_at(const SyntheticRun& s, int k) {
  if (!s.fem_mesh) return false;
  if (k == 0) return true;
  for (int m : s.mesh_increments) {
    if (m == k) return true;
  }
  return false;
}

}  // namespace

mushy::v1::FemMesh mesh(const SyntheticRun& s, int k) {
  const double r = reduction(s, k);
  const double h = kHeight0 * (1 - r), w = kWidth0 / (1 - r);
  const double ty = kWall * (1 - r), tx = kWall / (1 - r);
  const int gen = mesh_generation(s, k);
  // Structured lines: a columns over the cavity's half width, b over the wall; c rows over the
  // cavity's height, one over each wall. The cavity's cells are left out.
  const int a = gen == 0 ? 2 : 3, b = gen == 0 ? 1 : 2, c = gen == 0 ? 2 : 3;
  std::vector<double> xs, ys;
  for (int i = 0; i <= a; ++i) xs.push_back(0.5 * w * i / a);
  for (int i = 1; i <= b; ++i) xs.push_back(0.5 * w + tx * i / b);
  ys.push_back(-ty);
  for (int j = 0; j <= c; ++j) ys.push_back(h * j / c);
  ys.push_back(h + ty);
  const int nx = static_cast<int>(xs.size()) - 1, ny = static_cast<int>(ys.size()) - 1;
  auto in_cavity = [&](int i, int j) { return i < a && j >= 1 && j <= c; };
  std::vector<int> index((nx + 1) * (ny + 1), -1);
  std::vector<std::array<int, 4>> quads;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (in_cavity(i, j)) continue;
      quads.push_back({j * (nx + 1) + i, j * (nx + 1) + i + 1, (j + 1) * (nx + 1) + i + 1,
                       (j + 1) * (nx + 1) + i});  // counter-clockwise
    }
  }
  mushy::v1::FemMesh m;
  for (const auto& q : quads) {
    for (int g : q) {
      if (index[g] < 0) {
        index[g] = m.coords_size() / 2;
        m.add_coords(xs[g % (nx + 1)]);
        m.add_coords(ys[g / (nx + 1)]);
      }
      m.add_cells(static_cast<uint32_t>(index[g]));
    }
  }
  for (int e = 0; e < static_cast<int>(quads.size()); ++e) {
    m.add_effective_strain(mesh_strain(s, k, e));
    m.add_strain_rate(mesh_strain_rate(k, e));
    m.add_flow_stress(mesh_flow_stress(k, e));
    m.add_mean_stress(mesh_mean_stress(k, e));
  }
  m.set_generation(gen);
  m.set_axisymmetric(false);
  return m;
}

double grain_angle(int grain, int k) {
  return kGrainsAtZero[grain].angle - 0.03 * k;
}

RunInfo run_info() {
  RunInfo info;
  info.run_name = "synthetic";
  info.mode = "one-way";
  info.fem_backend = "kinematic";
  info.dem_backend = "ellipse-2d";
  info.case_text = "[run]\nname = \"synthetic\"\n";
  info.resolved_case = "[run]\nname = \"synthetic\"\nseed = 42\n";
  info.overrides = {"dem.grains.count=5", "run.seed=42"};
  info.seed = 42;
  info.software_version = "0.1.0-test";
  return info;
}

mushy::v1::InterfaceState interface(const SyntheticRun& s, int k) {
  const double r = reduction(s, k);
  if (s.billet) {  // no capsule: the dies only
    mushy::v1::InterfaceState st;
    st.set_increment(k);
    st.set_time(0.1 * k);
    st.set_reduction(r);
    st.set_upper_die(upper_die(s, k));
    st.set_lower_die(lower_die(s, k));
    return st;
  }
  const double h = kHeight0 * (1 - r), w = kWidth0 / (1 - r);  // constant area
  mushy::v1::InterfaceState st;
  st.set_increment(k);
  st.set_time(0.1 * k);
  st.set_reduction(r);
  const double xs[kNodes] = {-w / 2, 0, w / 2, w / 2, w / 2, 0, -w / 2, -w / 2};
  const double ys[kNodes] = {0, 0, 0, h / 2, h, h, h, h / 2};
  for (int i = 0; i < kNodes; ++i) {
    st.add_coords(xs[i]);
    st.add_coords(ys[i]);
    st.add_segments(i);
    st.add_segments((i + 1) % kNodes);
  }
  st.set_magnet_volume(w * h * 1e-3);
  if (s.magnet_pressure && k > 0) st.set_magnet_pressure(2e6 * k);
  st.set_mesh_quality(1.0);
  st.set_upper_die(h);
  st.set_lower_die(0.0);
  st.set_dimension_nodes(2);
  st.set_die_angle(s.die_angle);
  if (s.fem_mesh) {
    const double ty = kWall * (1 - r);
    st.set_upper_die(h + ty);
    st.set_lower_die(-ty);
    if (k > 0) st.set_die_load(die_load(k));
    st.set_mesh_quality(mesh_quality(s, k));
    st.set_remeshes(mesh_generation(s, k));
    if (has_mesh_at(s, k)) *st.mutable_mesh() = mesh(s, k);
  }
  return st;
}

mushy::v1::DemReport report(const SyntheticRun& s, int k) {
  const double r = reduction(s, k);
  const double h = kHeight0 * (1 - r), w = kWidth0 / (1 - r);
  mushy::v1::DemReport rep;
  rep.set_increment(k);
  rep.set_time(0.1 * k);
  rep.set_reduction(r);
  rep.set_steps(1000 * k);
  rep.set_time_step(1e-7);
  rep.set_alignment(alignment(s, k));
  rep.set_crop_loss(0.02 * k);
  rep.set_alignment_cropped(alignment(s, k) + 0.01);
  if (!s.billet) {  // a billet has no cavity to crop
    for (double v : {-w / 2 + 1e-4, 1e-4, w / 2 - 1e-4, h - 1e-4}) rep.add_crop_rectangle(v);
  }
  if (s.billet && k >= s.liquid_from) {
    auto* l = rep.mutable_liquid();
    l->set_cells(60 + 2 * k);
    l->set_active(40 + k);
    l->set_free_surface(10 + k);
    l->set_liquid_volume(1e-9 * (1 - 0.02 * k));
    l->set_billet_volume(billet_volume(k));
    l->set_mean_pressure(1e5 * (k + 1));
    l->set_max_pressure(3e5 * (k + 1));
    l->set_rebuilds(k);
    l->set_triangulation_time(0.001 * k);
    l->set_pressure_time(0.002 * k);
  }
  if (s.distribution_from_start || k > 1) {
    auto* d = rep.mutable_distribution();
    d->set_nx(kGrid);
    d->set_ny(kGrid);
    for (int row = 0; row < kGrid; ++row) {
      for (int col = 0; col < kGrid; ++col) {
        d->add_alignment(grid_alignment(k, row, col));
        d->add_count(static_cast<uint32_t>(grid_count(k, row, col)));
      }
    }
    d->set_x0(-w / 2);
    d->set_y0(0);
    d->set_x1(w / 2);
    d->set_y1(h);
  }
  rep.set_mean_interface_pressure(s.interface_pressure ? 1e6 * (1 + k)
                                                       : std::numeric_limits<double>::quiet_NaN());
  rep.set_interface_force(10.0 * k);
  rep.set_kinetic_energy(1e-6 * k);
  rep.set_elastic_energy(1e-3 * k);
  rep.set_energy_ratio(1e-3);
  rep.set_inertial_number(1e-4 * k);
  rep.set_contacts(100 + k);
  rep.set_wall_contacts(20 + k);
  rep.set_max_overlap(0.01 * k);
  rep.set_mean_overlap(0.001 * k);
  rep.set_contact_failures(k);
  rep.set_contact_evaluations(5000 * k);
  rep.set_drag_guard_hits(2 * k);
  auto* t = rep.mutable_timings();
  t->set_neighbour(0.01 * k);
  t->set_contact(0.02 * k);
  t->set_liquid(0.03 * k);
  t->set_integrate(0.04 * k);
  t->set_total(0.1 * k);
  rep.set_solid_fraction(0.7 + 0.001 * k);
  return rep;
}

mushy::v1::Frame frame(const SyntheticRun& s, int k) {
  if (s.billet) return billet_frame(s, k);
  const double r = reduction(s, k);
  mushy::v1::Frame f;
  f.set_count(kGrains);
  for (int i = 0; i < kGrains; ++i) {
    const Grain& g = kGrainsAtZero[i];
    f.add_position(g.x / (1 - r));
    f.add_position(g.y * (1 - r));
    f.add_angle(grain_angle(i, k));
    f.add_velocity(0.001 * i);
    f.add_velocity(-0.002 * k);
    f.add_omega(0.1 * i - 0.05 * k);
    f.add_force(1.0 * i);
    f.add_force(2.0 * k);
    f.add_semi_axes(g.a);
    f.add_semi_axes(g.b);
  }
  return f;
}

mushy::v1::SetupReply fem_setup(const SyntheticRun& s) {
  mushy::v1::SetupReply reply;
  if (!s.billet) *reply.mutable_interface() = interface(s, 0);  // mode "none": empty
  return reply;
}

mushy::v1::SetupReply dem_setup(const SyntheticRun& s) {
  mushy::v1::SetupReply reply;
  auto* p = reply.mutable_packing();
  p->set_steps(12345);
  p->set_wall_time(1.5);
  p->set_max_overlap(0.02);
  p->set_mean_overlap(0.004);
  p->set_residual_force(1e-4);
  p->set_solid_fraction(0.7);
  p->set_alignment(alignment(s, 0));
  p->set_converged(true);
  p->set_grain_minor_semi_axis(0.4e-3);
  p->set_time_step(1e-7);
  p->set_critical_time_step(3e-7);
  *reply.mutable_frame() = frame(s, 0);
  return reply;
}

IncrementTimes times(int k) {
  return {0.1 * k, 0.2 * k, 0.05 * k, 0.36 * k};
}

void write_run(const std::filesystem::path& h5, const SyntheticRun& s, int last, bool complete) {
  RunInfo info = run_info();
  if (s.fem_mesh) info.fem_backend = "dealii";
  if (s.billet) {
    info.mode = "none";
    info.fem_backend = "none";
    info.dem_backend = "disc-2d";
  }
  if (s.coupling) info.mode = "two-way-implicit";
  ResultsWriter w(h5, info);
  w.write_setup(fem_setup(s), dem_setup(s));
  write_increments(w, s, 1, last < 0 ? s.increments : last);
  if (complete) w.set_status("completed");
}

void write_increments(ResultsWriter& w, const SyntheticRun& s, int from, int to) {
  for (int k = from; k <= to; ++k) {
    const auto record = coupling_record(s, k);
    w.append_increment(interface(s, k), report(s, k), times(k), record ? &*record : nullptr);
    for (int fk : s.frame_increments) {
      if (fk == k) w.write_frame(frame(s, k), interface(s, k), reduction(s, k));
    }
  }
}

double coupling_residual(int k, int iterate) {
  return 1e-2 * k / std::pow(10.0, iterate - 1);
}

double coupling_difference(int k, int iterate) {
  return 1e4 * k / std::pow(10.0, iterate - 1);
}

double coupling_change(int k, int iterate) {
  return iterate == 1 ? std::numeric_limits<double>::quiet_NaN() : 1e-3 * k / iterate;
}

std::optional<CouplingRecord> coupling_record(const SyntheticRun& s, int k) {
  if (!s.coupling || std::find(s.uncoupled.begin(), s.uncoupled.end(), k) != s.uncoupled.end()) {
    return std::nullopt;
  }
  CouplingRecord r;
  r.iterations = coupling_iterations(k);
  for (int i = 1; i <= static_cast<int>(r.iterations); ++i) {
    r.history.push_back(
        {coupling_residual(k, i), coupling_change(k, i), coupling_difference(k, i)});
  }
  r.pressure_residual = r.history.back().pressure_residual;
  r.displacement_change = r.history.back().displacement_change;
  r.converged =
      std::find(s.not_converged.begin(), s.not_converged.end(), k) == s.not_converged.end();
  for (int j = 0; j < s.coupling_width; ++j) r.pressure.push_back(coupling_pressure(k, j));
  return r;
}

namespace {

std::filesystem::path process_dir() {
  return std::filesystem::temp_directory_path() /
         ("mushy_results_test_" + std::to_string(::getpid()));
}

// Removes this process's scratch files at the end unless MUSHY_KEEP_TEST_OUTPUT is set (then
// the files, plots included, stay for a look).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (std::getenv("MUSHY_KEEP_TEST_OUTPUT") != nullptr) return;
    std::error_code ignored;
    std::filesystem::remove_all(process_dir(), ignored);
  }
};

[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

}  // namespace

std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = process_dir() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace mushy::results::testing
