#pragma once
// Grain state as a structure of arrays: the hot loop streams through each field.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace mushy::dem {

struct Particles {
  // Kinematics (plane strain: x, y and the angle of the major axis from +x).
  std::vector<double> x, y, angle;
  std::vector<double> vx, vy, omega;
  // Accumulated loads of the current step.
  std::vector<double> fx, fy, torque;
  // Shape: a = major semi-axis (αr), b = minor semi-axis (r); discs have a == b.
  std::vector<double> a, b;
  // Inertia, already multiplied by the mass-scaling factor.
  std::vector<double> mass, inertia;

  std::size_t size() const { return x.size(); }

  void resize(std::size_t n) {
    for (auto* v : fields()) v->assign(n, 0.0);
  }

  void clear_loads() {
    std::fill(fx.begin(), fx.end(), 0.0);
    std::fill(fy.begin(), fy.end(), 0.0);
    std::fill(torque.begin(), torque.end(), 0.0);
  }

  std::vector<std::vector<double>*> fields() {
    return {&x, &y, &angle, &vx, &vy, &omega, &fx, &fy, &torque, &a, &b, &mass, &inertia};
  }
  std::vector<const std::vector<double>*> fields() const {
    return {&x, &y, &angle, &vx, &vy, &omega, &fx, &fy, &torque, &a, &b, &mass, &inertia};
  }
};

}  // namespace mushy::dem
