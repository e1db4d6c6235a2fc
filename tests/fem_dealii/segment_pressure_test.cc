// Two-way coupling with a pressure per interface segment: equal pressures against the uniform
// prescribed pressure (an independent formulation: the cavity's end-of-step volume), a
// non-uniform pressure's ordered response, its power against the volumes the segments sweep,
// the mirror pairing of the whole width's segments, the subdivided chain of a remesh, errors,
// and bit-identical repeats.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "fem_service/backends/dealii/capsule_solver.h"

namespace mushy::fem::capsule {
namespace {

// The default capsule (10 x 10 mm magnet, 14 x 14 mm capsule), coarse mesh, one step per 2 %.
Parameters capsule(Dimension dim) {
  Parameters p;
  p.geometry.dimension = dim;
  p.mesh.element_size = 1e-3;
  p.newton.max_reduction_step = 0.02;
  return p;
}

const char* name(Dimension dim) {
  return dim == Dimension::kPlaneStrain ? "plane strain" : "axisymmetric";
}

// The cavity pressure that holds the magnet's volume over the first 2 %: a realistic level.
double held_pressure(const Parameters& p) {
  CapsuleSolver s(p);
  return s.advance_to(0.02).magnet_pressure;
}

// The interface's segments (node k to k + 1): plane strain the closed whole section's, one per
// node; axisymmetric the open meridian profile's, one fewer.
std::size_t segment_count(const std::vector<Vec2>& poly, Dimension dim) {
  return dim == Dimension::kAxisymmetric ? poly.size() - 1 : poly.size();
}

// Per segment of the interface: f(midpoint, vertical?).
std::vector<double> per_segment(const std::vector<Vec2>& poly, Dimension dim,
                                const std::function<double(Vec2, bool)>& f) {
  std::vector<double> out;
  for (std::size_t k = 0; k < segment_count(poly, dim); ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    out.push_back(f(0.5 * (a + b), std::abs(b.x - a.x) < 1e-12));
  }
  return out;
}

// Segment weights of the mean: length, or the area swept about the axis (|x| = radius).
double weight(Vec2 a, Vec2 b, Dimension dim) {
  const double len = norm(b - a);
  return dim == Dimension::kAxisymmetric ? std::numbers::pi * (std::abs(a.x) + std::abs(b.x)) * len
                                         : len;
}

// Side walls (vertical segments) `factor` x mean, top and bottom lowered to keep the weighted mean.
std::vector<double> sides_and_flats(const std::vector<Vec2>& poly, Dimension dim, double mean,
                                    double factor) {
  double w_side = 0.0, w_flat = 0.0;
  for (std::size_t k = 0; k < segment_count(poly, dim); ++k) {
    const Vec2 a = poly[k], b = poly[(k + 1) % poly.size()];
    (std::abs(b.x - a.x) < 1e-12 ? w_side : w_flat) += weight(a, b, dim);
  }
  const double side = factor * mean, flat = (mean * (w_side + w_flat) - side * w_side) / w_flat;
  return per_segment(poly, dim, [&](Vec2, bool vertical) { return vertical ? side : flat; });
}

double largest_difference(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, norm(a[i] - b[i]));
  return d;
}

// Equal segment pressures reproduce the prescribed uniform pressure over two increments.
TEST(SegmentPressure, EqualPressuresReproduceThePrescribedPressure) {
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    const Parameters p = capsule(dim);
    const double pressure = held_pressure(p);
    CapsuleSolver uniform(p), segments(p);
    const std::vector<double> equal(segments.interface_segments(), pressure);
    ASSERT_EQ(equal.size(), segment_count(segments.interface_polygon(), dim));
    for (const double r : {0.02, 0.04}) {
      const auto a = uniform.advance_to(r, pressure);
      const auto b = segments.advance_with_segment_pressures(r, equal);
      const double scale = 7e-3;  // the capsule's half width
      const double dx =
          largest_difference(uniform.interface_polygon(), segments.interface_polygon());
      std::printf("%s at %.0f %%: interface %.1e of the size, load %+.1e, magnet power %+.1e\n",
                  name(dim), 100 * r, dx / scale, b.die_load / a.die_load - 1,
                  b.magnet_power / a.magnet_power - 1);
      EXPECT_LT(dx, 1e-10 * scale);
      EXPECT_NEAR(b.die_load / a.die_load, 1.0, 1e-10);
      EXPECT_NEAR(b.magnet_power / a.magnet_power, 1.0, 1e-8);
      EXPECT_EQ(b.magnet_pressure, pressure);
      EXPECT_EQ(b.steps, a.steps);
    }
  }
}

// Higher pressure on the side walls than on the top and bottom, at the same mean: the side
// walls end further out and the top and bottom closer together than under the uniform mean, and
// the power still balances.
TEST(SegmentPressure, HigherSidePressurePushesTheSideWallsOut) {
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    const Parameters p = capsule(dim);
    const double mean = held_pressure(p);
    CapsuleSolver uniform(p), graded(p);
    const auto poly0 = graded.interface_polygon();
    const auto pressures = sides_and_flats(poly0, dim, mean, 1.4);
    const auto a =
        uniform.advance_with_segment_pressures(0.02, std::vector<double>(pressures.size(), mean));
    const auto b = graded.advance_with_segment_pressures(0.02, pressures);
    EXPECT_NEAR(b.magnet_pressure / mean, 1.0, 1e-12);
    EXPECT_EQ(a.magnet_pressure, mean);

    const auto pu = uniform.interface_polygon(), pg = graded.interface_polygon();
    double side_u = 0.0, side_g = 0.0, top_u = -1e300, top_g = -1e300, bot_u = 1e300, bot_g = 1e300;
    int side_nodes = 0;
    for (std::size_t k = 0; k < poly0.size(); ++k) {
      if (std::abs(std::abs(poly0[k].x) - 5e-3) < 1e-12) {  // a side wall node
        side_u += std::abs(pu[k].x);
        side_g += std::abs(pg[k].x);
        ++side_nodes;
      }
      top_u = std::max(top_u, pu[k].y), top_g = std::max(top_g, pg[k].y);
      bot_u = std::min(bot_u, pu[k].y), bot_g = std::min(bot_g, pg[k].y);
    }
    const double sum = b.plastic_power + b.friction_power + b.magnet_power;
    const double sum_u = a.plastic_power + a.friction_power + a.magnet_power;
    std::printf(
        "%s, sides 1.4 x the mean %.4g MPa: side walls %+.3g um further out, cavity height %+.3g "
        "um than under the mean; power balance %.1e (uniform %.1e)\n",
        name(dim), mean / 1e6, 1e6 * (side_g - side_u) / side_nodes,
        1e6 * ((top_g - bot_g) - (top_u - bot_u)), sum / b.die_power - 1, sum_u / a.die_power - 1);
    EXPECT_GT(side_g - side_u, 1e-6 * side_nodes);  // more than 1 um on average
    EXPECT_LT(top_g - bot_g, top_u - bot_u - 1e-8);
    EXPECT_NEAR(sum / b.die_power, 1.0, 0.005);
    EXPECT_NEAR(sum_u / a.die_power, 1.0, 0.005);
  }
}

// The traction's power (at the end of the single step) against -sum_s p_s dV_s / dt from the
// interface before and after the step, dV_s the volume segment s sweeps into the cavity (minus
// the Green integral around a b b1 a1; plane strain x thickness over the whole width,
// axisymmetric the meridian profile revolved). The two differ by the step's second-order term: the
// gap must shrink in proportion to the step.
TEST(SegmentPressure, TractionPowerMatchesTheSweptVolumes) {
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    double gap[2];
    for (int i = 0; i < 2; ++i) {
      Parameters p = capsule(dim);
      const double step = i == 0 ? 0.01 : 0.0025;
      p.newton.max_reduction_step = step;
      const double mean = held_pressure(p);
      CapsuleSolver s(p);
      const auto poly0 = s.interface_polygon();
      const auto pressures = sides_and_flats(poly0, dim, mean, 1.4);
      const auto rep = s.advance_with_segment_pressures(step, pressures);
      ASSERT_EQ(rep.steps, 1u);
      const auto poly1 = s.interface_polygon();
      const auto c = [&](Vec2 q, Vec2 r) {
        return dim == Dimension::kAxisymmetric
                   ? std::numbers::pi / 3 * (r.y - q.y) * (q.x * q.x + q.x * r.x + r.x * r.x)
                   : 0.5 * p.geometry.thickness * (r.y - q.y) * (q.x + r.x);
      };
      const std::size_t n = poly0.size();
      double power = 0.0;
      for (std::size_t k = 0; k < segment_count(poly0, dim); ++k) {
        const std::size_t l = (k + 1) % n;
        const double swept = -(c(poly0[k], poly0[l]) + c(poly0[l], poly1[l]) +
                               c(poly1[l], poly1[k]) + c(poly1[k], poly0[k]));
        power -= pressures[k] * swept / rep.time;
      }
      gap[i] = rep.magnet_power / power - 1;
      std::printf(
          "%s, step %.2f %%: traction power %.6g W, from the swept volumes %.6g W (%+.2e)\n",
          name(dim), 100 * step, rep.magnet_power, power, gap[i]);
    }
    EXPECT_LT(std::abs(gap[0]), 0.05);
    EXPECT_LT(std::abs(gap[1]), 0.4 * std::abs(gap[0]));
  }
}

// Segment k of the whole width and its mirror image n - 1 - k act through their mean: a
// pressure field and its mirror image give the same motion, bit for bit.
TEST(SegmentPressure, MirroredPressuresGiveTheSameMotion) {
  const Parameters p = capsule(Dimension::kPlaneStrain);
  const double mean = held_pressure(p);
  CapsuleSolver left(p), right(p);
  const auto poly0 = left.interface_polygon();
  const auto field = [&](double sign) {
    return per_segment(poly0, Dimension::kPlaneStrain, [&, sign](Vec2 m, bool) {
      return mean * (1.0 + 0.3 * sign * m.x / 5e-3 + 0.2 * (m.y - 7e-3) / 5e-3);
    });
  };
  left.advance_with_segment_pressures(0.02, field(1.0));
  right.advance_with_segment_pressures(0.02, field(-1.0));
  const auto a = left.interface_polygon(), b = right.interface_polygon();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
  }
  // ... and differ from the uniform mean (the y gradient acts).
  CapsuleSolver flat(p);
  flat.advance_with_segment_pressures(0.02, std::vector<double>(poly0.size(), mean));
  EXPECT_GT(largest_difference(flat.interface_polygon(), a), 1e-8);
}

// A mesher that fails unless asked to subdivide: every remesh then takes the subdivision
// fall-back, which puts a midpoint (not reported) on each cavity wall edge.
std::filesystem::path subdividing_mesher() {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mushy-subdividing-gmsh-" + std::to_string(getpid()));
  std::ofstream f(path);
  f << "#!/bin/sh\nfor a in \"$@\"; do case \"$a\" in *.geo) g=\"$a\";; esac; done\n"
       "grep -q SubdivisionAlgorithm \"$g\" || exit 3\nexec gmsh \"$@\"\n";
  f.close();
  std::filesystem::permissions(path, std::filesystem::perms::owner_all);
  return path;
}

// After a subdivided remesh a reported segment spans two wall edges; both take its pressure.
TEST(SegmentPressure, ASubdividedChainCarriesEachSegmentsPressure) {
  const auto mesher = subdividing_mesher();
  for (const Dimension dim : {Dimension::kPlaneStrain, Dimension::kAxisymmetric}) {
    Parameters p = capsule(dim);
    p.remesh.mesher = mesher.string();
    const double pressure = held_pressure(p);
    CapsuleSolver uniform(p), segments(p), graded(p);
    const std::size_t n = segments.interface_segments();
    const std::size_t outer = segments.outer_boundary().size();
    for (CapsuleSolver* s : {&uniform, &segments, &graded}) {
      s->advance_to(0.04);
      s->remesh();
    }
    ASSERT_GT(segments.outer_boundary().size(), outer + outer / 2);  // midpoints were added
    ASSERT_EQ(segments.interface_segments(), n);
    const auto a = uniform.advance_to(0.06, pressure);
    const auto b = segments.advance_with_segment_pressures(0.06, std::vector<double>(n, pressure));
    EXPECT_LT(largest_difference(uniform.interface_polygon(), segments.interface_polygon()),
              1e-10 * 7e-3);
    EXPECT_NEAR(b.die_load / a.die_load, 1.0, 1e-10);
    const auto field = per_segment(graded.interface_polygon(), dim,
                                   [&](Vec2, bool v) { return pressure * (v ? 1.3 : 0.8); });
    const auto c = graded.advance_with_segment_pressures(0.06, field);
    const double sum = c.plastic_power + c.friction_power + c.magnet_power;
    std::printf("%s after a subdivided remesh: uniform load %+.1e; graded power balance %.2e\n",
                name(dim), b.die_load / a.die_load - 1, sum / c.die_power - 1);
    EXPECT_NEAR(sum / c.die_power, 1.0, 0.005);
    EXPECT_GT(largest_difference(graded.interface_polygon(), segments.interface_polygon()), 1e-8);
  }
  std::filesystem::remove(mesher);
}

TEST(SegmentPressure, AWrongCountOrANonFiniteValueIsRejected) {
  CapsuleSolver s(capsule(Dimension::kPlaneStrain));
  const std::size_t n = s.interface_segments();
  try {
    s.advance_with_segment_pressures(0.02, std::vector<double>(n + 1, 1e6));
    ADD_FAILURE() << "accepted a wrong count";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::to_string(n + 1) + " values"), std::string::npos) << what;
    EXPECT_NE(what.find(std::to_string(n) + " segments"), std::string::npos) << what;
  }
  std::vector<double> bad(n, 1e6);
  bad[3] = std::nan("");
  EXPECT_THROW(s.advance_with_segment_pressures(0.02, bad), std::invalid_argument);
  EXPECT_EQ(s.reduction(), 0.0);  // nothing was done
}

// Two fresh solvers given the same increments agree bit for bit (the orchestrator resumes a run
// by re-advancing the FEM).
TEST(SegmentPressure, FreshSolversRepeatBitForBit) {
  const Parameters p = capsule(Dimension::kAxisymmetric);
  CapsuleSolver a(p), b(p);
  const auto field =
      sides_and_flats(a.interface_polygon(), Dimension::kAxisymmetric, held_pressure(p), 1.3);
  for (const double r : {0.02, 0.04, 0.06}) {
    const auto ra = a.advance_with_segment_pressures(r, field);
    const auto rb = b.advance_with_segment_pressures(r, field);
    EXPECT_EQ(ra.die_load, rb.die_load);
    const auto pa = a.interface_polygon(), pb = b.interface_polygon();
    for (std::size_t i = 0; i < pa.size(); ++i) {
      EXPECT_EQ(pa[i].x, pb[i].x);
      EXPECT_EQ(pa[i].y, pb[i].y);
    }
  }
}

}  // namespace
}  // namespace mushy::fem::capsule
