// The 3D engine's checkpoint (Engine3D::write_state / read_state): a run of N steps, written,
// continued M steps; a fresh engine reading the file and running the same M steps ends with
// the same bits (spheres in a revolved profile that moves, spheroids between dies that move),
// while a fresh engine given only the grains (no contact history) does not. Truncated,
// corrupted, other-parameter, other-shape and inconsistent files are refused with a message
// naming the problem, and the engine is left as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "dem_service/state/state_file.h"
#include "fixture3d.h"
#include "support/random.h"

namespace mushy::dem3d {
namespace {

using testing::kR;
using testing::thesis_params;
constexpr double r = kR;

template <class Alloc>  // std::vector<double> or a Particles3D field (GrainField)
bool same_bits(const std::vector<double, Alloc>& x, const std::vector<double, Alloc>& y) {
  return x.size() == y.size() &&
         (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
}

// Which particle fields differ (empty: none).
std::string differing_fields(const Particles3D& p, const Particles3D& q) {
  static const char* kNames[] = {"x",  "y",  "z",  "qw", "qx", "qy",   "qz",     "vx",
                                 "vy", "vz", "wx", "wy", "wz", "fx",   "fy",     "fz",
                                 "tx", "ty", "tz", "a",  "b",  "mass", "i_axis", "i_perp"};
  auto fp = const_cast<Particles3D&>(p).fields();
  auto fq = const_cast<Particles3D&>(q).fields();
  std::string out;
  for (std::size_t k = 0; k < fp.size(); ++k)
    if (!same_bits(*fp[k], *fq[k])) out += std::string(out.empty() ? "" : ", ") + kNames[k];
  return out;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Grains on a lattice of spacing `dxy` across and `dz` along z inside ρ ≤ rho_max,
// z_lo ≤ z ≤ z_hi, random velocities up to `speed` (m/s) and spins; `a` = 0 for spheres, else
// spheroids with the axis tilted from z by up to 0.15 rad about a random horizontal axis.
Particles3D lattice_grains(double dxy, double dz, double rho_max, double z_lo, double z_hi,
                           double a, double speed, std::uint64_t seed) {
  Random rng(seed);
  std::vector<testing::Grain> g;
  for (double z = z_lo; z <= z_hi; z += dz)
    for (double x = -rho_max; x <= rho_max; x += dxy)
      for (double y = -rho_max; y <= rho_max; y += dxy) {
        if (std::hypot(x, y) > rho_max) continue;
        testing::Grain q;
        q.c = {x + rng.uniform(-0.05, 0.05) * r, y + rng.uniform(-0.05, 0.05) * r, z};
        q.v = {rng.uniform(-speed, speed), rng.uniform(-speed, speed), rng.uniform(-speed, speed)};
        q.omega = {rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3)};
        q.a = a;
        if (a > 0.0) {
          const double phi = rng.uniform(0.0, 2 * std::numbers::pi);
          q.q = Quaternion::from_axis_angle({std::cos(phi), std::sin(phi), 0.0},
                                            rng.uniform(0.0, 0.15));
        }
        g.push_back(q);
      }
  return testing::grains(g);
}

Engine3DParams sphere_params() {
  Engine3DParams p = thesis_params();
  p.laws = {6.5e10, 1.5e10, 0.2, 0.2};  // damped, so the dashpots dissipate
  p.friction = 0.3;
  p.wall_friction = 0.3;
  p.gravity = {0, 0, -300.0};  // strong, so the grains lean on the walls within the run
  return p;
}

Engine3DParams spheroid_params() {
  Engine3DParams p = sphere_params();
  p.aspect_ratio = 1.5;
  p.pair_method = PairMethod3D::kCommonNormal;
  return p;
}

// A can closed by the profile only, with a neck (a reflex ring edge) halfway up.
std::vector<Vec2> can(double radius, double height, double squeeze) {
  return {{0, 0},
          {radius, 0},
          {radius, 0.45 * height},
          {radius * squeeze, 0.5 * height},
          {radius, 0.55 * height},
          {radius, height},
          {0, height}};
}

// Counts of touching contacts with a tangential spring and with a warm start, so the tests
// know the history they claim to carry is there.
struct History {
  int springs = 0, warm = 0;
};
History history(const NeighbourList3D& n) {
  History h;
  for (const PairEntry3D& e : n.pairs()) {
    if (e.touching && norm(e.gamma) > 0.0) ++h.springs;
    if (e.touching && std::isfinite(e.warm)) ++h.warm;
  }
  for (const WallEntry3D& w : n.walls())
    if (w.touching && norm(w.gamma) > 0.0) ++h.springs;
  return h;
}

template <class Engine>
void expect_same_state(const Engine& a, const Engine& b) {
  EXPECT_EQ(differing_fields(a.particles(), b.particles()), "");
  EXPECT_TRUE(same_bits(a.time(), b.time()));
  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_TRUE(same_bits(a.dissipated(), b.dissipated()));
  EXPECT_EQ(a.profile().node_list(), b.profile().node_list());
  EXPECT_EQ(a.measure().geometry.evaluations, b.measure().geometry.evaluations);
  EXPECT_EQ(a.neighbours().builds(), b.neighbours().builds());
}

void expect_same_stats(const IncrementStats3D& a, const IncrementStats3D& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_TRUE(same_bits(a.mean_wall_force, b.mean_wall_force));
  EXPECT_TRUE(same_bits(a.dissipated, b.dissipated));
  EXPECT_TRUE(same_bits(a.segment_force, b.segment_force));
}

TEST(StateFile3D, SpheresInAMovingProfileContinueBitForBit) {
  const double radius = 6 * r, height = 12 * r;
  SphereEngine e(sphere_params());
  e.set_profile(can(radius, height, 0.9));
  e.place(
      lattice_grains(2.1 * r, 2.1 * r, radius - 1.2 * r, 1.2 * r, height - 1.2 * r, 0.0, 0.3, 7));
  std::printf("[ measured ] %zu spheres, dt = %.3e s\n", e.particles().size(), e.time_step());
  e.run(1500);
  const double dt = e.time_step();
  // The profile in motion: the can squeezed to 95 % over 1000 steps, written halfway.
  e.advance_profile(can(0.97 * radius, height, 0.88), 500 * dt);
  const History h = history(e.neighbours());
  std::printf("[ measured ] at the checkpoint: %d springs, %d warm starts, %llu builds\n",
              h.springs, h.warm, static_cast<unsigned long long>(e.neighbours().builds()));
  ASSERT_GT(h.springs, 10);  // the history the file must carry is there

  dem::StateWriter w;
  e.write_state(w);
  const dem::StateFile file = dem::StateFile::parse(w.bytes(), "memory");
  const IncrementStats3D s1 = e.advance_profile(can(0.95 * radius, height, 0.86), 500 * dt);
  const IncrementStats3D s1b = e.run(300);

  SphereEngine f(sphere_params());
  f.read_state(file);
  const IncrementStats3D s2 = f.advance_profile(can(0.95 * radius, height, 0.86), 500 * dt);
  const IncrementStats3D s2b = f.run(300);
  expect_same_state(e, f);
  expect_same_stats(s1, s2);
  expect_same_stats(s1b, s2b);
  EXPECT_GT(s1.mean_wall_force, 0.0);

  // Negative control: the same grains without the contact history (and with the clock reset)
  // do not continue the run, so the comparison above can fail.
  SphereEngine g(sphere_params());
  g.read_state(file);
  Particles3D grains = g.particles();
  g.place(grains);
  g.advance_profile(can(0.95 * radius, height, 0.86), 500 * dt);
  g.run(300);
  EXPECT_NE(differing_fields(e.particles(), g.particles()), "");
}

TEST(StateFile3D, SpheroidsBetweenMovingDiesContinueBitForBit) {
  for (const PairMethod3D method : {PairMethod3D::kCommonNormal, PairMethod3D::kPerramWertheim}) {
    Engine3DParams p = spheroid_params();
    p.pair_method = method;
    const double radius = 6 * r, height = 12 * r;
    SpheroidEngine e(p);
    e.set_dies(0.0, height);
    e.set_profile({{radius, 0.0}, {radius, height}});
    e.place(lattice_grains(2.03 * r, 3.05 * r, radius - 1.6 * r, 1.6 * r, height - 1.6 * r, 1.5 * r,
                           0.05, 11));
    e.run(1000);
    const double dt = e.time_step();
    e.advance_dies(0.0, 0.9 * height, 1000 * dt);
    const History h = history(e.neighbours());
    std::printf("[ measured ] %zu spheroids: %d springs, %d warm starts at the checkpoint\n",
                e.particles().size(), h.springs, h.warm);
    ASSERT_GT(h.springs, 5);
    ASSERT_GT(h.warm, 2);

    const std::string path =
        (std::filesystem::temp_directory_path() / "mushy_state_file3d_test.state").string();
    e.save_file(path);
    const IncrementStats3D s1 = e.advance_dies(0.0, 0.85 * height, 600 * dt);

    SpheroidEngine f(p);
    f.restore_file(path);
    std::filesystem::remove(path);
    const IncrementStats3D s2 = f.advance_dies(0.0, 0.85 * height, 600 * dt);
    expect_same_state(e, f);
    expect_same_stats(s1, s2);
    EXPECT_TRUE(same_bits(s1.mean_die_force, s2.mean_die_force));
    EXPECT_EQ(s1.geometry.evaluations, s2.geometry.evaluations);
    EXPECT_EQ(s1.geometry.failures, s2.geometry.failures);
    EXPECT_DOUBLE_EQ(f.dies().upper(), 0.85 * height);
  }
}

// A small written engine for the refusal tests.
std::string small_state(const Engine3DParams& p) {
  SphereEngine e(p);
  e.set_profile(can(4 * r, 8 * r, 0.9));
  e.set_dies(0.0, 8 * r);
  e.place(lattice_grains(2.1 * r, 2.1 * r, 2.5 * r, 1.2 * r, 6.5 * r, 0.0, 0.3, 3));
  e.run(200);
  dem::StateWriter w;
  e.write_state(w);
  return w.bytes();
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(not refused)";
}

std::uint64_t fnv1a(std::string_view data) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : data) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

TEST(StateFile3D, DamagedFilesAreRefused) {
  const std::string bytes = small_state(sphere_params());
  const std::string truncated =
      refusal([&] { dem::StateFile::parse(bytes.substr(0, bytes.size() - 9), "t.state"); });
  EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  const std::string corrupted = refusal([&] { dem::StateFile::parse(flipped, "c.state"); });
  EXPECT_NE(corrupted.find("corrupted"), std::string::npos) << corrupted;
  const std::string missing = refusal([&] {
    SphereEngine e(sphere_params());
    e.restore_file("/nonexistent/dir/x.state");
  });
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
  // A state file without the 3D engine's section (e.g. the 2D engine's) names what it has.
  dem::StateWriter w;
  w.begin_section("engine");
  w.put_u64(0);
  w.end_section();
  const std::string other = refusal([&] {
    SphereEngine e(sphere_params());
    e.read_state(dem::StateFile::parse(w.bytes(), "2d.state"));
  });
  EXPECT_NE(other.find("no section 'engine3d' (it has: engine)"), std::string::npos) << other;
  // Nothing to write before the grains are placed.
  const std::string empty = refusal([&] {
    SphereEngine e(sphere_params());
    dem::StateWriter x;
    e.write_state(x);
  });
  EXPECT_NE(empty.find("no grains"), std::string::npos) << empty;
}

TEST(StateFile3D, AFileOfOtherParametersOrShapeIsRefusedAndTheEngineKept) {
  const dem::StateFile file = dem::StateFile::parse(small_state(sphere_params()), "run.state");
  // The target engine has a state of its own, which a refused read must leave.
  Engine3DParams other = sphere_params();
  other.friction = 0.25;
  SphereEngine e(other);
  e.set_profile(can(4 * r, 8 * r, 0.9));
  e.place(lattice_grains(2.1 * r, 2.1 * r, 2.5 * r, 1.2 * r, 6.5 * r, 0.0, 0.3, 5));
  e.run(10);
  const Particles3D before = e.particles();
  const std::string m = refusal([&] { e.read_state(file); });
  std::printf("[ message  ] %s\n", m.c_str());
  EXPECT_NE(m.find("contact.friction = 0.3, but this engine has contact.friction = 0.25"),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("run.state"), std::string::npos) << m;
  EXPECT_EQ(differing_fields(before, e.particles()), "");
  EXPECT_EQ(e.step_count(), 10u);
  EXPECT_TRUE(e.dies().empty());

  Engine3DParams time_step = sphere_params();
  time_step.time_step = 1e-9;
  const std::string t = refusal([&] { SphereEngine(time_step).read_state(file); });
  EXPECT_NE(t.find("time.time_step"), std::string::npos) << t;

  const std::string shape = refusal([&] { SpheroidEngine(sphere_params()).read_state(file); });
  EXPECT_NE(shape.find("grains.shape = sphere, but this engine has grains.shape = spheroid"),
            std::string::npos)
      << shape;
}

TEST(StateFile3D, AnInconsistentFileWithAValidChecksumIsRefusedAndTheEngineKept) {
  // The time step is the last value checked: a file that passes every earlier check and fails
  // there must still leave the engine untouched (nothing committed before the end).
  SphereEngine src(sphere_params());
  src.set_profile(can(4 * r, 8 * r, 0.9));
  src.place(lattice_grains(2.1 * r, 2.1 * r, 2.5 * r, 1.2 * r, 6.5 * r, 0.0, 0.3, 3));
  src.run(50);
  dem::StateWriter w;
  src.write_state(w);
  std::string bytes = w.bytes();
  const double dt = src.time_step(), bad = -dt;
  constexpr std::size_t kHeader = 8 + 4 + 8;
  const std::size_t at = bytes.find(std::string(reinterpret_cast<const char*>(&dt), sizeof dt));
  ASSERT_NE(at, std::string::npos);
  std::memcpy(bytes.data() + at, &bad, sizeof bad);
  const std::uint64_t sum =
      fnv1a(std::string_view(bytes).substr(kHeader, bytes.size() - kHeader - 8));
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, sizeof sum);
  const dem::StateFile file = dem::StateFile::parse(bytes, "bad.state");

  SphereEngine e(sphere_params());
  e.set_dies(0.0, 8 * r);
  e.place(lattice_grains(2.1 * r, 2.1 * r, 2.5 * r, 1.2 * r, 6.5 * r, 0.0, 0.1, 9));
  e.run(20);
  const Particles3D before = e.particles();
  const std::string m = refusal([&] { e.read_state(file); });
  EXPECT_NE(m.find("time_step"), std::string::npos) << m;
  EXPECT_EQ(differing_fields(before, e.particles()), "");
  EXPECT_EQ(e.step_count(), 20u);
  EXPECT_TRUE(e.profile().empty());
  EXPECT_FALSE(e.dies().empty());
}

// The step's loops on several threads (run.threads) give the run of one thread bit for bit:
// spheres with drag relative to the moving cavity's liquid (enough of them that the drag and
// the integration are split; sphere pairs stay on one thread), and spheroids squeezed between
// dies (their contacts split).
TEST(Threads3D, SpheresInAMovingProfileGiveTheSameBitsOnOneTwoOrThreeThreads) {
  const double radius = 22 * r, height = 46 * r;
  const auto run = [&](std::uint32_t threads) {
    Engine3DParams p = sphere_params();
    p.threads = threads;
    p.liquid = LiquidKind3D::kDrag;
    p.liquid_viscosity = 8e-3;
    auto e = std::make_unique<SphereEngine>(p);
    e->set_profile(can(radius, height, 0.9));
    e->place(lattice_grains(2.05 * r, 2.05 * r, 0.88 * radius - 1.2 * r, 1.2 * r, height - 1.2 * r,
                            0.0, 0.3, 5));
    e->run(200);
    std::vector<IncrementStats3D> s;
    s.push_back(e->advance_profile(can(0.97 * radius, height, 0.88), 200 * e->time_step()));
    s.push_back(e->run(100));
    return std::pair{std::move(e), s};
  };
  const auto [one, s1] = run(1);
  ASSERT_GT(one->particles().size(), 4096u);  // the integration is split on 2 threads
  EXPECT_GT(s1[0].mean_wall_force, 0.0);
  for (std::uint32_t t : {2u, 3u}) {
    const auto [many, s2] = run(t);
    ASSERT_EQ(many->threads(), t);
    expect_same_state(*one, *many);
    for (std::size_t k = 0; k < s1.size(); ++k) expect_same_stats(s1[k], s2[k]);
  }
}

TEST(Threads3D, SpheroidsBetweenMovingDiesGiveTheSameBitsOnOneOrTwoThreads) {
  const double radius = 6 * r, height = 12 * r;
  const auto run = [&](std::uint32_t threads) {
    Engine3DParams p = spheroid_params();
    p.threads = threads;
    p.pair_method = PairMethod3D::kPerramWertheim;
    auto e = std::make_unique<SpheroidEngine>(p);
    e->set_dies(0.0, height);
    e->set_profile({{radius, 0.0}, {radius, height}});
    e->place(lattice_grains(2.03 * r, 3.05 * r, radius - 1.6 * r, 1.6 * r, height - 1.6 * r,
                            1.5 * r, 0.05, 11));
    e->run(500);
    const IncrementStats3D s = e->advance_dies(0.0, 0.9 * height, 800 * e->time_step());
    return std::pair{std::move(e), s};
  };
  const auto [one, s1] = run(1);
  const auto [two, s2] = run(2);
  ASSERT_EQ(two->threads(), 2u);
  EXPECT_GT(one->neighbours().pairs().size(), 2 * 16u);  // the contacts are split
  EXPECT_GT(s1.geometry.evaluations, 0u);
  expect_same_state(*one, *two);
  expect_same_stats(s1, s2);
  EXPECT_EQ(s1.geometry.evaluations, s2.geometry.evaluations);
  EXPECT_EQ(s1.geometry.failures, s2.geometry.failures);
  EXPECT_TRUE(same_bits(s1.mean_die_force, s2.mean_die_force));
}

}  // namespace
}  // namespace mushy::dem3d
