#pragma once
// Independent references for the 3D geometry tests: random rotations, dense sampling of the
// spheroid surface and of directions, never the iterative code under test (only the support
// function, itself checked against sampling in spheroid_test.cc).
#include <algorithm>
#include <cmath>
#include <vector>

#include "dem_service/shapes/3d/spheroid.h"
#include "support/quaternion.h"
#include "support/random.h"

namespace mushy::dem::testing {

constexpr double kPi = 3.14159265358979323846;

// Uniform random rotation (Shoemake).
inline Quaternion random_rotation(Random& rng) {
  const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
  const double s1 = std::sqrt(1.0 - u1), s2 = std::sqrt(u1);
  return {s1 * std::sin(2.0 * kPi * u2), s1 * std::cos(2.0 * kPi * u2),
          s2 * std::sin(2.0 * kPi * u3), s2 * std::cos(2.0 * kPi * u3)};
}

inline Vec3 random_unit(Random& rng) {
  const double z = rng.uniform(-1.0, 1.0), t = rng.uniform(0.0, 2.0 * kPi);
  const double s = std::sqrt(1.0 - z * z);
  return {s * std::cos(t), s * std::sin(t), z};
}

// Surface point at polar angle θ (from the axis) and azimuth φ, in the world.
inline Vec3 surface_point(const Spheroid& s, double theta, double phi) {
  const Vec3 body{s.b * std::sin(theta) * std::cos(phi), s.b * std::sin(theta) * std::sin(phi),
                  s.a * std::cos(theta)};
  return s.centre + rotate(s.orientation, body);
}

// A dense grid of surface points (n_theta × n_phi).
inline std::vector<Vec3> sample_surface(const Spheroid& s, int n_theta, int n_phi) {
  std::vector<Vec3> pts;
  pts.reserve(static_cast<std::size_t>((n_theta + 1) * n_phi));
  for (int i = 0; i <= n_theta; ++i)
    for (int k = 0; k < n_phi; ++k)
      pts.push_back(surface_point(s, kPi * i / n_theta, 2.0 * kPi * k / n_phi));
  return pts;
}

// Separation along the unit n: D = r·n − h_i(n) − h_j(−n). Its maximum over n is minus the
// overlap along the common normal (for separated bodies, plus their distance).
inline double separation(const Spheroid& i, const Spheroid& j, Vec3 n) {
  return dot(j.centre - i.centre, n) - support(i, n) - support(j, n);
}

struct ReferenceContact {
  double overlap;  // −max D
  Vec3 normal;     // argmax
};

// Fibonacci sampling of the sphere of directions, then a shrinking pattern search.
inline ReferenceContact reference_contact(const Spheroid& i, const Spheroid& j,
                                          int samples = 20000) {
  Vec3 best_n{1, 0, 0};
  double best = -1e300;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < samples; ++k) {
    const double z = 1.0 - 2.0 * (k + 0.5) / samples, rr = std::sqrt(1.0 - z * z);
    const Vec3 n{rr * std::cos(golden * k), rr * std::sin(golden * k), z};
    const double v = separation(i, j, n);
    if (v > best) {
      best = v;
      best_n = n;
    }
  }
  double h = 0.05;
  while (h > 1e-13) {
    const Vec3 t1 = any_perpendicular(best_n), t2 = cross(best_n, t1);
    bool moved = false;
    for (const Vec3 d : {t1, -t1, t2, -t2, normalized(t1 + t2), normalized(-t1 - t2),
                         normalized(t1 - t2), normalized(t2 - t1)}) {
      const Vec3 n = normalized(best_n + h * d);
      const double v = separation(i, j, n);
      if (v > best) {
        best = v;
        best_n = n;
        moved = true;
      }
    }
    if (!moved) h *= 0.5;
  }
  return {-best, best_n};
}

}  // namespace mushy::dem::testing
