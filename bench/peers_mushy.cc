// The mushy side of bench/peers.py: the scene "spheres-static" of bench/peers/*_walls.in (the
// peer inputs of ../shared/bench/peers/ with flat frictional walls on all six sides) built with
// the 3D sphere engine's API, run for a number of steps on this thread, timed in thread CPU
// time. Prints one line of key=value pairs (peers.py reads it); --positions FILE writes the
// final positions as "id x y z" (%.17g, ids 1.. in LAMMPS's create_atoms order) for the check
// against the peer's dump.
//
//   peers_mushy --side 20 --steps 2000 [--positions FILE]
//
// The scene, as the peers have it: spheres of diameter 1 mm on the simple-cubic lattice of
// spacing 1 mm, x, y = 0 .. side−1 mm, z = 1 .. side−1 mm, at k × 1e-3 m exactly as LAMMPS
// places them (checked against its dump), density 7860 kg/m³, velocity (0.1, 0, −0.1) mm/s, no
// gravity, no liquid, no mass scaling, dt = 1e-8 s, skin 0.1 mm. Pair law: the engine's
// "linear-spring" normal law and "coulomb-spring" tangential law with K_n = 6.5e7, K_t = 1.5e7
// N/m, μ = 0.1, and damping ratios converted from the peers' γ (F = −m_eff γ v) for the pair's
// m_eff = m/2 (all grains are equal): ζ = γ m_eff / (2 √(m_eff K)).
// Walls: the engine's walls are the two dies and a revolved profile, so the six planes (x, y at
// −1 and side mm, z at 0 and side + 0.5 mm) are an external load (Engine3D::set_external_load),
// LAMMPS's fix wall/gran hooke/history written out (the nearer of each fix's two planes, m_eff =
// m, history per grain and wall, lever arm = radius). It loops over every grain every step, as
// the peers' fixes do; its time is the engine's "liquid" phase.
// Where the laws of mushy and LAMMPS differ (mushy's normal force never pulls; its contact point
// is the middle of the overlap, LAMMPS's lever arm is the radius; the tangential spring is
// turned onto the tangent plane keeping its length, LAMMPS projects it; the slip reset), the
// scene cannot tell: all grains move together, no pair has a relative velocity and no grain
// reaches a wall in 2000 steps. Pairs of the lattice are listed (3 per grain) and evaluated each
// step, the lattice's round-off makes some of them touch (by ~1e-18 m).
//
// Measured 2026-12-25 14:37 on the shared 2-core machine (other sessions running), Debian's
// LAMMPS 20220106 and LIGGGHTS 3.8.0: `bench/peers.py --repeat 5`, medians, M grain-steps per
// CPU second, one core:
//   spheres   LAMMPS  LIGGGHTS  mushy   mushy/LAMMPS
//   7,600     19.5    15.7      17.3    0.89
//   62,400    17.5    14.4      16.1    0.92
//   (990,000  15.8    11.8      14.6    0.93   --sides 100 --steps 200 --repeat 1; 442 B/grain)
// Before this branch's engine changes (same script, 13:56): mushy/LAMMPS 0.83 and 0.60. Largest
// position difference from LAMMPS (and LIGGGHTS) after 2000 steps: 2.0e-15 m (7,600), 3.3e-15 m
// (62,400), against 2.8e-9 m of motion. Split of mushy's step at 62,400 before → after: contact
// 50.4 → 66.4 %, integration 43.5 → 24.4 %, neighbour list 1.8 → 2.5 %, walls 4.4 → 6.7 %
// (whole run 11.82 → 7.54 CPU s). Details: bench/README.md, "Peers".
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "dem_service/engine3d/engine3d.h"

namespace mushy::dem3d {
namespace {

constexpr double kSpacing = 1e-3, kRadius = 0.5e-3, kDensity = 7860.0;
constexpr double kKn = 6.5e7, kKt = 1.5e7, kGammaN = 5e6, kGammaT = 2.5e6, kMu = 0.1;
constexpr double kDt = 1e-8, kSkin = 1e-4;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One fix wall/gran hooke/history with two parallel planes lo < hi across `axis`: each grain
// meets the nearer one (as LAMMPS's FixWallGran::post_force), with the shear history of
// FixWallGran::hooke_history.
struct PeerWallPair {
  int axis = 2;
  double lo = 0.0, hi = 0.0;
  std::vector<Vec3> shear;  // per grain

  // Returns 0: the bench does not account the walls' dissipation (no grain reaches them).
  double apply(Particles3D& p, double dt) {
    if (shear.size() != p.size()) shear.assign(p.size(), Vec3{});
    const GrainField* xs[3] = {&p.x, &p.y, &p.z};
    const GrainField& c = *xs[axis];
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r_i = p.b[i];
      const double del1 = c[i] - lo, del2 = hi - c[i];
      const double d = del1 < del2 ? del1 : -del2;  // from the wall to the centre
      if (d * d > r_i * r_i) {
        shear[i] = {};
        continue;
      }
      Vec3 del{};
      (axis == 0 ? del.x : axis == 1 ? del.y : del.z) = d;
      const double rsq = d * d, r = std::sqrt(rsq), rinv = 1.0 / r, rsqinv = 1.0 / rsq;
      const Vec3 vr = p.velocity(i);  // the walls are at rest
      const double vnnr = dot(vr, del);
      const Vec3 vt = vr - del * (vnnr * rsqinv);
      const Vec3 wr = p.omega(i) * (r_i * rinv);
      const double meff = p.mass[i];
      const double ccel = kKn * (r_i - r) * rinv - meff * kGammaN * vnnr * rsqinv;
      const Vec3 vtr = vt + cross(del, wr);
      Vec3& s = shear[i];
      s += vtr * dt;
      const double shrmag = norm(s);
      s -= del * (dot(s, del) * rsqinv);
      Vec3 fs = -(s * kKt + vtr * (meff * kGammaT));
      const double fsm = norm(fs), fn = kMu * std::abs(ccel * r);
      if (fsm > fn) {
        if (shrmag != 0.0) {
          const Vec3 damp = vtr * (meff * kGammaT / kKt);
          s = (s + damp) * (fn / fsm) - damp;
          fs = fs * (fn / fsm);
        } else {
          fs = {};
        }
      }
      const Vec3 f = del * ccel + fs;
      p.add_force(i, f);
      p.add_torque(i, cross(del, fs) * (-r_i * rinv));
    }
    return 0.0;
  }
};

struct Options {
  int side = 20;
  std::uint64_t steps = 2000;
  std::string positions;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    const bool has_value = k + 1 < argc;
    if (a == "--side" && has_value) {
      o.side = std::atoi(argv[++k]);
    } else if (a == "--steps" && has_value) {
      o.steps = std::strtoull(argv[++k], nullptr, 10);
    } else if (a == "--positions" && has_value) {
      o.positions = argv[++k];
    } else {
      std::fprintf(stderr, "usage: peers_mushy --side N --steps S [--positions FILE]\n");
      std::exit(2);
    }
  }
  if (o.side < 2) {
    std::fprintf(stderr, "peers_mushy: --side must be at least 2\n");
    std::exit(2);
  }
  return o;
}

int run(const Options& o) {
  // LAMMPS's create_atoms order: x fastest, then y, then z.
  Particles3D g;
  const auto side = static_cast<std::size_t>(o.side);
  g.resize(side * side * (side - 1));
  std::size_t n = 0;
  for (std::size_t k = 1; k < side; ++k)
    for (std::size_t j = 0; j < side; ++j)
      for (std::size_t i = 0; i < side; ++i, ++n) {
        g.set_position(n, {static_cast<double>(i) * kSpacing, static_cast<double>(j) * kSpacing,
                           static_cast<double>(k) * kSpacing});
        g.set_velocity(n, {1e-4, 0.0, -1e-4});
        g.a[n] = g.b[n] = kRadius;
      }

  const double mass = kDensity * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius;
  const double m_eff = 0.5 * mass;
  Engine3DParams p;
  p.density = kDensity;
  p.normal_law = "linear-spring";
  p.tangential_law = "coulomb-spring";
  p.laws = {kKn, kKt, kGammaN * m_eff / (2.0 * std::sqrt(m_eff * kKn)),
            kGammaT * m_eff / (2.0 * std::sqrt(m_eff * kKt))};
  p.friction = p.wall_friction = kMu;
  p.time_step = kDt;
  p.neighbour_skin = kSkin / kRadius;
  p.max_overlap = 1.0;
  auto e = std::make_unique<SphereEngine>(p);
  e->place(g);
  PeerWallPair walls[3] = {{0, -kSpacing, static_cast<double>(side) * kSpacing, {}},
                           {1, -kSpacing, static_cast<double>(side) * kSpacing, {}},
                           {2, 0.0, (static_cast<double>(side) + 0.5) * kSpacing, {}}};
  e->set_external_load([&walls](Particles3D& q, double, double dt) {
    double power = 0.0;
    for (auto& w : walls) power += w.apply(q, dt);
    return power;
  });

  const double c0 = thread_cpu_seconds();
  const IncrementStats3D s = e->run(o.steps);
  const double cpu = thread_cpu_seconds() - c0;
  const double total = s.timings.total > 0.0 ? s.timings.total : 1.0;
  const double grain_steps = static_cast<double>(n) * static_cast<double>(o.steps);
  std::size_t touching = 0;
  for (const auto& pe : e->neighbours().pairs()) touching += pe.touching ? 1 : 0;
  std::printf(
      "grains=%zu steps=%llu cpu_s=%.6f grain_steps_per_cpu_s=%.6g contact_pct=%.1f "
      "integrate_pct=%.1f neighbour_pct=%.1f walls_pct=%.1f pairs=%zu touching=%zu "
      "bytes_per_grain=%.0f "
      "dt=%.3g\n",
      n, static_cast<unsigned long long>(o.steps), cpu, grain_steps / cpu,
      100.0 * s.timings.contact / total, 100.0 * s.timings.integrate / total,
      100.0 * s.timings.neighbour / total, 100.0 * s.timings.liquid / total,
      e->neighbours().pairs().size(), touching,
      static_cast<double>(e->memory_bytes()) / static_cast<double>(n), e->time_step());

  if (!o.positions.empty()) {
    FILE* f = std::fopen(o.positions.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "peers_mushy: cannot write %s\n", o.positions.c_str());
      return 1;
    }
    const Particles3D& q = e->particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      std::fprintf(f, "%zu %.17g %.17g %.17g\n", i + 1, q.x[i], q.y[i], q.z[i]);
    std::fclose(f);
  }
  return 0;
}

}  // namespace
}  // namespace mushy::dem3d

int main(int argc, char** argv) {
  return mushy::dem3d::run(mushy::dem3d::parse(argc, argv));
}
