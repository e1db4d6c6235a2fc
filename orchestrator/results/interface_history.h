// The interface history of an earlier run, read from its results.h5: what replay mode feeds the
// DEM instead of a live FEM (no FEM process is started). Every value is the one the FEM sent
// (doubles stored exactly), so a replayed DEM run sees the same interfaces as the live one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mushy/v1/mushy.pb.h"

namespace mushy::results {

class InterfaceHistory {
 public:
  // Throws std::runtime_error naming the file when it has no capsule interface (a billet or
  // fem-only run) or cannot be read.
  explicit InterfaceHistory(const std::filesystem::path& h5);

  // Increments recorded after the setup (rows - 1).
  std::uint32_t increments() const { return static_cast<std::uint32_t>(rows_ - 1); }
  // The interface at increment k (0 = undeformed), as the FEM service sent it.
  v1::InterfaceState at(std::uint32_t k) const;
  const std::string& run_status() const { return status_; }

 private:
  std::size_t rows_ = 0, nodes_ = 0;
  std::vector<double> coords_;  // [rows, nodes, 2]
  std::vector<std::uint32_t> segments_;
  std::vector<double> time_, reduction_, magnet_volume_, magnet_pressure_, die_load_;
  std::vector<double> mesh_quality_, upper_die_, lower_die_, remeshes_;
  double die_angle_ = 0.0;
  bool meridian_ = false;  // /interface@meridian
  std::string status_;
};

}  // namespace mushy::results
