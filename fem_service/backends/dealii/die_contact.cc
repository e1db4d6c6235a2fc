// Die contact on plain node positions; see die_contact.h.
#include "fem_service/backends/dealii/die_contact.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fem_service/backends/dealii/cavity_constraint.h"

namespace mushy::fem::capsule::internal {

DieGeometry::DieGeometry(const Parameters& p)
    : angle_(p.dies.angle),
      speed_(p.dies.speed),
      height_(p.geometry.height),
      // Concave dies first touch the capsule at its outer edge, convex and flat ones on the axis.
      x_ref_(p.dies.angle > 0.0 ? p.geometry.width / 2 : 0.0) {}

double DieGeometry::y(int die, double x, double reduction) const {
  const double tn = std::tan(angle_);
  const double h = height_ * (1.0 - reduction);
  return die == kLowerDie ? (x - x_ref_) * tn : h - (x - x_ref_) * tn;
}

std::array<double, 2> DieGeometry::normal(int die) const {
  const double s = std::sin(angle_), c = std::cos(angle_);
  return die == kLowerDie ? std::array<double, 2>{-s, c} : std::array<double, 2>{-s, -c};
}

std::array<double, 2> DieGeometry::tangent(int die) const {
  const double s = std::sin(angle_), c = std::cos(angle_);
  return die == kLowerDie ? std::array<double, 2>{c, s} : std::array<double, 2>{c, -s};
}

std::array<double, 2> DieGeometry::velocity(int die) const {
  return die == kLowerDie ? std::array<double, 2>{0.0, 0.0} : std::array<double, 2>{0.0, -speed_};
}

std::vector<int> initial_contacts(const std::vector<Vec2>& x, const std::vector<char>& on_boundary,
                                  const std::vector<char>& on_interface, const DieGeometry& dies,
                                  double height) {
  std::vector<int> contact(x.size(), kNoDie);
  const double tol = 1e-9 * height;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!on_boundary[k] || on_interface[k]) continue;
    if (x[k].y <= dies.y(kLowerDie, x[k].x, 0.0) + tol) contact[k] = kLowerDie;
    if (x[k].y >= dies.y(kUpperDie, x[k].x, 0.0) - tol) contact[k] = kUpperDie;
  }
  return contact;
}

unsigned detect_new_contacts(std::vector<Vec2>& x, const std::vector<char>& on_boundary,
                             const std::vector<char>& on_interface, std::vector<int>& contact,
                             const DieGeometry& dies, double reduction) {
  unsigned added = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!on_boundary[i] || on_interface[i] || contact[i] != kNoDie) continue;
    for (const int die : {kLowerDie, kUpperDie}) {
      const double y = dies.y(die, x[i].x, reduction);
      if ((die == kLowerDie && x[i].y <= y) || (die == kUpperDie && x[i].y >= y)) {
        x[i].y = y;
        contact[i] = die;
        ++added;
      }
    }
  }
  return added;
}

unsigned release_tensile_nodes(std::vector<int>& contact, const std::vector<double>& node_normal) {
  double scale = 0.0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] != kNoDie) scale = std::max(scale, std::abs(node_normal[i]));
  unsigned released = 0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i] != kNoDie && node_normal[i] < -1e-6 * scale) {
      contact[i] = kNoDie;
      ++released;
    }
  return released;
}

void contact_areas(const std::vector<std::array<unsigned, 2>>& boundary_edges,
                   const std::vector<Vec2>& x, const std::vector<int>& contact, bool axisymmetric,
                   double thickness, std::vector<double>& node_area) {
  std::fill(node_area.begin(), node_area.end(), 0.0);
  for (const auto& [i, j] : boundary_edges) {
    if (contact[i] == kNoDie || contact[i] != contact[j]) continue;
    const double len = point_distance(x[i], x[j]);
    if (axisymmetric) {
      const double ri = x[i].x, rj = x[j].x;
      node_area[i] += std::numbers::pi * len * (3 * ri + rj) / 4;
      node_area[j] += std::numbers::pi * len * (ri + 3 * rj) / 4;
    } else {
      node_area[i] += thickness * len / 2;
      node_area[j] += thickness * len / 2;
    }
  }
}

NodeFriction node_friction(const Parameters& p, const DieGeometry& dies, int die, double k,
                           double area, double normal_force, Vec2 velocity, bool secant) {
  NodeFriction f;
  f.force = p.friction.law == FrictionLaw::kFrictionFactor
                ? p.friction.coefficient * k * area
                : p.friction.coefficient * std::max(normal_force, 0.0);
  if (f.force == 0.0) return f;
  const double u0 = p.friction.regularisation * p.dies.speed;
  const auto tg = dies.tangent(die);
  const auto vd = dies.velocity(die);
  f.tangent = tg;
  f.slip = tg[0] * (velocity.x - vd[0]) + tg[1] * (velocity.y - vd[1]);
  const double s = f.slip;
  f.phi = (2.0 / std::numbers::pi) * std::atan(s / u0);
  const double dphi = (2.0 / std::numbers::pi) * u0 / (u0 * u0 + s * s);
  f.stiffness = f.force * (secant && std::abs(s) > 1e-3 * u0 ? f.phi / s : dphi);
  return f;
}

}  // namespace mushy::fem::capsule::internal
